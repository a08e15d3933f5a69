// Demonstration trials of the drawer task (Sec. 3.1, 3.2): the per-trial CSV format that
// `walkreach demos generate` writes and `walkreach train` reads. Retargeted motion capture
// can be written in the same format. docs/primitives.md describes it.
//
//   # walkreach-demo v1                         first line, exactly
//   # key=value                                 metadata (start_distance_m, object_depth_m, ...)
//   time_s,segment,action,event,pelvis_x_m,pelvis_y_m,pelvis_yaw_rad,<joint>...
//   0.000,0,1,LHS,0.000000,...
//
// time_s    [s] strictly increasing, uniform or not
// segment   0,1,2,... one per action instance; a new segment is an action boundary
// action    1 normal step | 2 shortened step, left hand to the handle | 3 standing:
//           pull the drawer (left hand), reach the object (right hand)
// event     foot events: LHS/RHS (left/right heel strike), LTO/RTO (toe off), or empty
// pelvis_*  [m], [rad] horizontal pelvis position and yaw, world frame, x toward the drawer
// <joint>   [rad] HRP-2 joint names (firmware/model/hrp2_robot.hpp); the 18 upper-body
//           joints are required, the 12 leg joints optional (full-body mode needs them).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace walkreach::demos {

// HRP-2 joint names in the model's order (firmware/model/hrp2_robot.hpp).
const std::vector<std::string>& hrp2_joint_names();
// Indices (into hrp2_joint_names) of the upper-body joints: chest, head, arms (18).
const std::vector<int>& upper_body_joints();

// Thrown with "FILE:LINE: what is wrong".
struct DemoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Trial {
  std::map<std::string, std::string> meta;  // "# key=value" lines
  std::vector<std::string> joint_names;     // joint columns, in file order
  std::vector<double> time;                 // [s]
  std::vector<int> segment, action;
  std::vector<std::string> event;
  std::vector<double> pelvis_x, pelvis_y, pelvis_yaw;  // [m], [m], [rad]
  std::vector<std::vector<double>> joints;             // [sample][joint column] [rad]

  double meta_number(const std::string& key) const;  // throws DemoError if absent
  int column(const std::string& joint) const;        // -1 if absent
};

void write_trial_csv(const std::string& path, const Trial& trial);
// Validates as it reads: header, required columns, numbers, NaN, monotonic time,
// segment/action consistency. Errors name the file and line.
Trial read_trial_csv(const std::string& path);
// Reads every trial*.csv of a directory (sorted); at least `min_trials`.
std::vector<Trial> read_trials(const std::string& dir, int min_trials = 3);

}  // namespace walkreach::demos
