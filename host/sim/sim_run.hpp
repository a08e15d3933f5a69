// Closed-loop simulation run: the firmware controller (firmware/control) against the ODE
// model through the in-process HAL backend (hal/sim), in lockstep, with the per-tick log,
// the stick-figure frames and metrics.json (docs/sim.md). Used by `walkreach sim` and the
// simulator tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/control/walking.hpp"
#include "hal/types.hpp"
#include "sim/simulation.hpp"

namespace walkreach::host {

enum class Motion : std::uint8_t {
  stand = 0,         // hold the initial posture
  squat = 1,         // knees +0.35 rad and back, twice (hip and ankle pitch share it)
  weight_shift = 2,  // hip/ankle roll 0.12 rad: pelvis over the left foot, over the right, back
};
const char* name(Motion m);
[[nodiscard]] bool parse_motion(const std::string& text, Motion& out);

// Named postures the run can start from and hold ("half-sitting").
[[nodiscard]] bool named_posture(const std::string& posture, std::vector<double>& q);
std::vector<std::string> posture_names();

struct Push {
  double time_s = -1.0;                              // [s] <0: none
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N] world, at the root body
  double duration_s = 0.1;                           // [s]
};

// The walk to the drawer (docs/sim.md "Walking to the drawer"): the walking controller
// (firmware/control/walking.hpp) with its tables, a goal at `goal_at_s` and an optional
// goal jump. The scene holds the cabinet where the last goal puts it.
struct WalkRun {
  bool enabled = false;
  std::string model_table, primitive_table;  // files (kind model, kind primitives)
  hal::Goal goal{};                          // relative to the pelvis at goal_at_s
  double goal_at_s = 0.5;
  double jump_at_s = -1.0;                   // [s] <0: none
  double jump_to_m = 0.0;                    // [m] new drawer distance from the start, world x
  double settle_s = 2.0;                     // [s] standing after the return before the run ends
  double max_duration_s = 40.0;
  control::WalkingConfig controller;
  // The executed motion as a demonstration (walkreach-demo v1, docs/primitives.md): every
  // tick of the walking state (the synthesis' actions as segments, the heel strikes as
  // events, the simulator's pelvis and measured joints), written at the end of the run.
  // The training loop of Sec. 4.3 learns from these (docs/eval.md). Empty: none.
  std::string executed_csv;
  // The naive baseline (Sec. 4.5, control::NaivePlayer): a full-body primitive table played
  // to the servos, without the WPG, the dynamic filter and the IK (docs/eval.md).
  bool naive = false;
};

struct RunConfig {
  sim::SimConfig sim;         // robot, physics, scene; initial_q is set from `posture`
  std::string posture = "half-sitting";
  double duration_s = 10.0;
  Motion motion = Motion::stand;
  Push push;
  std::string out_dir;        // empty: no files
  bool write_logs = true;     // log.csv and frames.csv in out_dir (false: metrics.json only)
  int frames_every_ticks = 20;  // stick-figure frames every 0.1 s
  WalkRun walk;
};

struct Statistics {  // fixed-bin percentiles of per-tick compute time
  double median = 0.0, p99 = 0.0, max = 0.0;
};

struct RunResult {
  sim::SceneConfig scene;  // the scene as built (walks: the cabinet at the last goal)
  bool fell = false;          // the simulator's fall, or the controller's (fell_by)
  double fall_time_s = -1.0;
  // who saw the fall: "simulator" (docs/sim.md "Fall detection"), "controller" (the walking
  // controller measured a tilt beyond fall_tilt and stopped, docs/control.md "Falls";
  // the simulator's criteria may not be met then, the robot held leaning), "" no fall
  std::string fell_by;
  double simulated_s = 0.0;
  std::uint64_t ticks = 0;
  // Ticks where the HAL refused a read or a write or the controller's tick failed (and a
  // refused deactivate): 0 in a healthy run.
  std::uint64_t tick_errors = 0;
  double wall_s = 0.0;
  double real_time_factor = 0.0;
  // ZMP [mm]: measured (ankle F/T) against the reference (CoM ground projection while no
  // WPG provides one) and against the kinematic multibody ZMP (sim/multibody_zmp.hpp)
  double zmp_error_rms_mm[2] = {0.0, 0.0};
  double zmp_lateral_std_mm = 0.0;
  double zmp_measured_y_min_mm = 0.0;  // lateral excursion of the measured ZMP, world frame
  double zmp_measured_y_max_mm = 0.0;
  double zmp_multibody_rms_mm = 0.0;
  double force_sum_error_max_pct = 0.0;  // |sum Fz - m g| / m g while static (stand), after 2 s
  double grf_peak_N = 0.0;               // peak normal force on one foot
  double ankle_pitch_torque_peak_Nm = 0.0;
  // The two peaks per controller state (the walk: standing, walking, reaching, ...), in the
  // order first visited: the paper's limits (30 N m, 800 N) are about the walking (Fig. 15,
  // 16); the impacts of the other states are reported apart.
  struct StatePeaks {
    std::string state;
    double grf_N = 0.0, ankle_pitch_Nm = 0.0;
    double zmp_margin_min_mm = 0.0;  // measured ZMP to the support polygon's edge, smallest (NaN: none)
    std::uint64_t ticks = 0;
  };
  std::vector<StatePeaks> peaks_by_state;
  double torque_limit_ratio_max = 0.0;   // max over joints and physics steps of |tau| / limit
  std::uint64_t torque_saturated_steps = 0;  // physics steps with some joint at its limit
  std::uint64_t leg_torque_saturated_steps = 0;  // ... with some leg joint at its limit
  Statistics tick_us;                    // controller tick (read + tick + write) [us]
  std::uint64_t heap_allocations = 0;    // inside the controller tick path after start
  std::uint64_t sim_heap_allocations = 0;  // inside the physics steps (ODE)
  bool heap_counted = false;
  std::string log_path, frames_path, metrics_path;

  // ---- the walk (WalkRun) ----
  bool walk = false;
  std::string goal_verdict = "none";      // of the last goal (control::GoalRefusal name)
  int replans = 0;
  // the controller's guarded reach (docs/control.md "Reach"): whether the right hand's way
  // down stopped at a contact, and the largest measured-to-commanded distance while armed
  bool reach_contact = false;
  double reach_contact_deviation_mm = 0.0;
  std::vector<std::string> state_sequence;
  bool reached = false;                   // right hand within 2 cm of the object at the end of the reach
  bool handle_grasped = false;
  double drawer_opening_m = 0.0;
  double hand_error_handle_m = -1.0;      // left hand to the handle when the gripper closes (<0: never)
  double hand_error_object_m = -1.0;      // right hand to the object at the end of the reach
  std::vector<double> landings_x, planned_landings_x;  // [m] world x of each heel strike
  std::vector<double> steps_m, planned_steps_m;        // [m] between successive heel strikes
  double reach_distance_m = -1.0, planned_reach_m = -1.0;  // pelvis to object, walking direction
  double reach_from_stance_m = -1.0;  // the middle of the soles to the object, at the same instant
  double drawer_opening_at_reach_m = -1.0;  // the drawer's opening at the same instant
  double zmp_multibody_error_rms_mm[2] = {0.0, 0.0};   // sim multibody ZMP vs the WPG reference
  double zmp_multibody_error_median_mm[2] = {0.0, 0.0};  // median |error|, the same ticks (robust to impacts)
  // The controller's measured ZMP (control::measured_zmp: its F/T readings on its own
  // kinematics and odometry) against the simulator's (the same readings on the ODE bodies'
  // poses), both in the pelvis frame: median and largest |difference| over the ticks where
  // both have one [mm], and those ticks
  double zmp_controller_error_median_mm = 0.0, zmp_controller_error_max_mm = 0.0;
  std::size_t zmp_controller_ticks = 0;
  double zmp_error_median_mm[2] = {0.0, 0.0};            // measured ZMP vs the reference, median |error|
  // Fig. 14: the standard deviation of the measured ZMP's lateral deviation from the
  // reference over each single-support interval of the walk (the simulator's contacts;
  // intervals of at least 0.2 s) [mm]
  std::vector<double> zmp_lateral_std_by_stance_mm;
  double zmp_support_margin_min_mm = 0.0; // measured ZMP to the support polygon edge (negative: outside)
  bool back_in_half_sitting = false;      // joints within 0.02 rad of half-sitting at the end
  double final_joint_error_rad = 0.0;
};

// Runs the closed loop. Throws std::runtime_error on bad configuration (unknown posture,
// missing URDF, non-positive duration, unwritable output directory).
RunResult run_simulation(const RunConfig& config);

// Writes metrics.json for a result (keys: docs/sim.md "Metrics").
void write_metrics(const RunConfig& config, const RunResult& result, const std::string& path);

}  // namespace walkreach::host
