// The walking-and-reaching controller: the composer of the stages of the paper's control
// architecture (Sec. 3.3-3.4, Fig. 8; docs/control.md has the data flow, the frames and
// the state machine):
//
//   goal (relative to the pelvis when it arrives) -> odometry frame
//     -> step planner (firmware/planner) -> LWLR (firmware/primitives)
//     -> synthesis, run AHEAD of the robot by the filter's window: a ring of future
//        upper-body postures and pelvis references (the dynamic filter previews them)
//     -> WPG (firmware/wpg) with the pelvis velocity and yaw-rate references
//     -> dynamic filter (firmware/filter): CoM correction from the multibody ZMP error
//     -> IK (firmware/ik): feet 6D, CoM + correction, waist; hands (priority 2) during the
//        reach; the primitives' upper body (priority 3)
//     => joint targets for position-controlled servos. No balance feedback (the paper
//        plays its trajectories open loop): sensors feed the odometry only.
//
// State machine (table-driven, numbered transitions, as firmware/canopen/cia402.cpp):
//   standing -1-> walking -3-> reaching -4-> holding -5-> returning -6-> standing
//   walking -2-> walking (goal changed: re-plan), any -7-> stopped (fault).
//
// Model / Data split (as firmware/model/model.hpp): WalkingModel is constant after
// init_model() (tables bound, stage models built); WalkingData holds every state and
// workspace. No heap; every loop bounded; time comes in as ticks.
//
// Frames: "odometry frame" (the controller's world): origin and axes of the pelvis ground
// projection when the controller started; x forward, y left, z up. Every stage plans in
// it (the WPG's world frame is the odometry frame). [m], [rad], [s].
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/common/drawer_task.hpp"
#include "firmware/control/goal_check.hpp"
#include "firmware/filter/dynamic_filter.hpp"
#include "firmware/ik/ik.hpp"
#include "firmware/model/model.hpp"
#include "firmware/planner/planner.hpp"
#include "firmware/primitives/primitive_model.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "firmware/wpg/wpg.hpp"
#include "hal/types.hpp"

namespace walkreach::control {

enum class WalkState : std::uint8_t {
  standing = 0,   // holding the stance (half-sitting), goals accepted
  walking = 1,    // the planned steps (actions 1 and 2 of Sec. 3.1)
  reaching = 2,   // standing: the left hand opens the drawer, the right reaches (action 3)
  holding = 3,    // the right hand at the object, hands hold
  returning = 4,  // back to half-sitting in place
  stopped = 5,    // after a fault: the last targets held
};
const char* name(WalkState s);

// Events of the state machine; each tick raises at most one.
enum class WalkEvent : std::uint8_t {
  none = 0,
  goal_accepted = 1,
  goal_changed = 2,
  walk_done = 3,      // the WPG stands after the last planned step
  reach_done = 4,     // the reach schedule ended
  hold_done = 5,
  returned = 6,       // half-sitting reached
  fault = 7,
};
const char* name(WalkEvent e);

// One numbered transition of the table (docs/control.md "State machine").
struct WalkTransition {
  std::uint8_t number;
  WalkState from;
  WalkEvent event;
  WalkState to;
};
// The transition for (state, event), or nullptr if the event does nothing in that state.
const WalkTransition* find_transition(WalkState state, WalkEvent event);

// Why a goal was refused (beyond the frame checks of check_goal()).
enum class [[nodiscard]] GoalRefusal : std::uint8_t {
  none = 0,
  invalid = 1,        // check_goal() refused it (see GoalVerdict)
  behind = 2,         // the drawer is behind the pelvis (distance <= standoff)
  unreachable = 3,    // the planner found no step sequence
  not_ready = 4,      // no tables (model, primitives) loaded
  busy = 5,           // reaching / holding / returning: goals only while standing or walking
};
const char* name(GoalRefusal r);
// The checks every goal passes before it is planned, in this order: not_ready (`ready`
// false), behind (a drawer closer than kMinDrawerDistance), invalid (check_goal, its
// verdict in `verdict`), busy (`accepting` false: the controller takes no goal now).
GoalRefusal screen_goal(const hal::Goal& goal, bool ready, bool accepting, bool has_goal,
                        std::uint16_t active_sequence, GoalVerdict& verdict);

enum class HandMode : std::uint8_t {
  primitives = 0,  // the upper body exactly as synthesized (the paper)
  ik = 1,          // + priority-2 hand tasks toward the handle and the object
};

// Where the footsteps come from (docs/control.md "Footsteps").
enum class FootstepSource : std::uint8_t {
  planner = 0,  // the step planner's footsteps, fixed in the WPG (the robot stands where the plan says)
  wpg = 1,      // the WPG places them from the velocity reference (Herdt et al. 2010)
};
const char* name(FootstepSource s);

struct WalkingConfig {
  // Scene geometry the goal frame does not carry (docs/control.md "Goal"), the task's of
  // firmware/common/drawer_task.hpp: [m], laterals left of the drawer's centre line
  double handle_height = task::kHandleHeight;          // handle centre above the ground
  double handle_protrusion = task::kHandleProtrusion;  // handle centre in front of the drawer front
  double handle_lateral = task::kHandleLateral;
  double object_height = task::kObjectHeight;          // object centre above the ground
  double object_lateral = task::kObjectLateral;
  double pull_distance = task::kDrawerPull;            // how far the left hand pulls the drawer
  double drawer_top_height = task::kDrawerTopHeight;   // the right hand goes in over the drawer front
  double reach_clearance = 0.06;                       // [m] above the drawer front's top, on the way in and out
  double via_inset = 0.05;                             // [m] the via point behind the pulled drawer's front
  double via_max_back = 0.15;                          // [m] ... and at most this far back from the reach end (deep objects)
  double max_pull_correction = 0.05;                   // [m] largest move of the reach end by the measured pull
  double drawer_bottom_height = task::kObjectHeight - 0.5 * task::kObjectSize;  // the object rests on it
  // [m] the right hand's reach end at least this high above the drawer's bottom: the wrist
  // link reaches 34 mm below the hand frame, and sent to the object's centre (30 mm above
  // the bottom) the hand pressed the bottom with 90-400 N (docs/control.md "Reach" item 7)
  double reach_end_above_bottom = 0.038;
  // [m] a guarded reach: the right hand measured this far from where it is commanded (its
  // arm's and the chest's measured joints against the commanded ones) on its way down to
  // the object is a contact; the hand then stays where it is measured (docs/control.md "Reach")
  double reach_contact_distance = 0.005;
  double exit_clearance = 0.10;                        // [m] in front of the drawer front, where the right hand leaves to
  // With the hand tasks, the right hand points along its way down into the drawer (via
  // point to object) from the reach's start until it is back up at the via point, so that
  // the wrist trails the hand above the front (docs/control.md "Reach"; ik::IkTargets
  // pointing).
  bool reach_pointing = true;
  bool blend_pointing = false;  // blend the pointing axis in from the hand's at the reach's start (docs/control.md "Reach")
  // With the hand tasks, the reach posture (priority 3), reached while the left hand opens
  // the drawer: the chest yaw [rad] that turns the right shoulder toward the drawer (13 cm
  // closer at 0.4 rad), and the right arm's joints shoulder to wrist [rad] (RARM_JOINT0-5),
  // the upper arm forward and out, so that the forearm passes above the drawer front: the
  // null space of the hand task (pointing on: one dimension, the elbow's swivel) follows it
  // (docs/control.md "Reach").
  double reach_chest_yaw = 0.4;
  double reach_arm_posture[ik::kArmTaskJoints] = {-1.20, -0.85, 1.57, -0.71, 1.00, -1.00};
  // Reach schedule after the walk, [s] (docs/control.md "Reach").
  double approach_time = 1.0;      // left hand to the handle
  double grasp_time = 0.4;         // gripper closing
  double pull_time = 1.4;
  double reach_time = 1.2;         // right hand to the object
  double hold_time = 1.0;
  double return_time = 2.5;        // back to half-sitting
  double lift_time = 2.0;          // before it: the right hand back out over the drawer front
  double stow_time = 1.2;          // then the right hand back beside the body, the posture back to the walk's
  double gripper_closed = -0.3;    // [rad] gripper target when closed (sim grasp below 0)
  // [rad] the measured BODY tilt (IMU, yaw removed) beyond which the robot is falling: the
  // walk stops (fault, `fell`; docs/control.md "Falls"). Walking tilts it by at most
  // ~0.05 rad; the simulator calls 0.60 rad a fall (docs/sim.md "Fall detection").
  double fall_tilt = 0.35;
  HandMode hands = HandMode::ik;
  FootstepSource footsteps = FootstepSource::planner;  // docs/control.md "Footsteps"
  filter::FilterConfig filter;
  // com_height is replaced by the model's (half-sitting CoM). Two departures from the WPG's
  // defaults, measured in the ODE simulation with the servos open loop (docs/control.md
  // "Walking open loop"): a ZMP-centring weight beta = 1 (jrl-walkgen's 1e-6 keeps the ZMP
  // on the inner sole edge, where the unmodelled swing-leg dynamics tip the robot over the
  // swing side) and a reachable region ending 0.30 m ahead (0.45 m lets the first step
  // from standstill stretch the trailing knee beyond the leg's reach at half-sitting height).
  wpg::WpgConfig wpg = [] {
    wpg::WpgConfig c;
    c.beta = 1.0;
    c.step_x_max = 0.30;
    return c;
  }();
  // the shoulder rolls kept off the chest (docs/control.md "Reach")
  ik::IkConfig ik = [] {
    ik::IkConfig c;
    c.shoulder_roll_inward = 0.1;
    return c;
  }();
};

inline constexpr int kAheadTicks = filter::kMaxWindowTicks + 8;  // synthesis run-ahead ring

// Constant after init_model().
struct WalkingModel {
  WalkingConfig config;
  const model::Model* robot = nullptr;                 // model table, outlives this
  const primitives::PrimitiveModel* primitives = nullptr;
  planner::PlannerModel planner;
  wpg::WpgModel wpg;
  ik::IkModel ik;
  filter::FilterModel filter;
  model::ConfigVector half_sitting = model::ConfigVector::Zero();  // soles on z = 0
  double waist_height = 0.0;   // [m] base height in half-sitting
  double com_height = 0.0;     // [m] whole-body CoM height in half-sitting (the LIPM's)
  int gripper[2] = {-1, -1};   // [right, left] gripper joints
  int hand_frame[2] = {-1, -1};
  int imu_frame = -1;          // CHEST_IMU, -1 if the model has none
  int ft_frame[2] = {-1, -1};  // [right, left] ankle F/T sensor frames (R/LLEG_FORCE_SENSOR)
  int ahead_ticks = 0;         // synthesis run-ahead (the filter window)
  bool valid = false;
};

Status init_model(const WalkingConfig& config, const model::Model& robot,
                  const primitives::PrimitiveModel& primitives, WalkingModel& out);

// One entry of the run-ahead ring: what the synthesis produced for a future tick.
struct AheadSample {
  double posture[capacity::kMaxJoints] = {};  // [rad] model order (legs: half-sitting)
  double v_ref = 0.0, omega_ref = 0.0;        // [m/s], [rad/s]
  std::int16_t action = -1;                   // planned action index, -1: plan finished
};

struct Odometry {
  double base_position[3] = {};   // [m] pelvis (BODY origin), odometry frame
  double base_yaw = 0.0;          // [rad]
  double stance_position[3] = {}; // [m] stance sole, odometry frame
  int stance = 1;                 // ik::kRight / ik::kLeft
  double imu_yaw_offset = 0.0;    // [rad] IMU yaw at start
  double base_tilt[2] = {};       // [rad] measured BODY tilt about world x, y (rotation vector, yaw removed)
};

struct WalkingData {
  WalkState state = WalkState::standing;
  WalkEvent last_event = WalkEvent::none;
  std::uint32_t tick = 0;          // ticks since start
  std::uint32_t state_tick = 0;    // ticks in the current state
  // goal, odometry frame
  hal::Goal goal{};                // as received (pelvis frame)
  double goal_drawer_x = 0.0, goal_drawer_y = 0.0, goal_depth = 0.0;  // [m] odometry frame
  double goal_yaw = 0.0;           // [rad] the goal frame's x axis (pelvis yaw at arrival)
  double drawer_yaw = 0.0;         // [rad] that axis in the plan frame, fixed at the reach's start
  double plan_origin_x = 0.0, plan_origin_y = 0.0;  // [m] pelvis when the plan started
  double plan_yaw = 0.0;           // [rad] the plan's x axis (the goal frame's when the plan started)
  int walk_start_step = 0;         // the WPG's step when the walk started (footstep n supports step + 1 + n)
  wpg::FootstepPlan footstep_plan; // the planner's footsteps, odometry frame (FootstepSource::planner)
  double lateral_velocity = 0.0;   // [m/s] side-step reference, odometry frame
  bool has_goal = false;
  GoalRefusal last_refusal = GoalRefusal::none;
  GoalVerdict last_verdict = GoalVerdict::accepted;
  std::uint32_t refused = 0, replans = 0;
  bool fell = false;               // the measured tilt passed config.fall_tilt: stopped on it
  // stages
  planner::Plan plan;
  primitives::SynthesisData synthesis;
  AheadSample ahead[kAheadTicks];
  std::uint32_t ahead_head = 0;    // synthesis tick of ring[0]... see walking.cpp
  std::uint32_t consumed = 0;      // synthesis ticks consumed by the robot
  std::uint32_t produced = 0;      // synthesis ticks produced
  bool synthesis_active = false;
  wpg::WpgData wpg;
  wpg::WpgOutput wpg_out;
  bool stop_requested = false;
  filter::FilterData filter;
  filter::FilterOutput filter_out;
  filter::UpperBodyTargets upper_now;
  ik::IkData ik;                   // ik.model_data: FK of the commanded q (plan frame)
  model::Data odometry_data;       // FK of the measured joints, base at the origin
  ik::IkTargets targets;
  model::ConfigVector q = model::ConfigVector::Zero();  // commanded configuration (base: planned)
  Odometry odometry;
  // reach
  double reach_start_hand[2][3] = {};  // [m] hand positions when the reach began
  double handle[3] = {}, object[3] = {};  // [m] targets, odometry frame (at reach start)
  bool hand_active[2] = {false, false};
  bool hand_pointing[2] = {false, false};  // the hand's pointing task (ik::IkTargets) on
  double reach_axis[3] = {0.0, 0.0, -1.0}; // plan frame, unit: via point to reach end (the right hand's pointing)
  double reach_axis_start[3] = {0.0, 0.0, -1.0};  // plan frame, unit: the right hand's wrist-to-hand at the reach's start
  double hand_axis[2][3] = {{0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}};  // this tick's pointing axes (plan frame, unit)
  bool grasp_anchored = false;         // the left hand task anchored at the grasp
  bool pull_measured = false;          // the reach end corrected by the measured pull
  bool reach_contact = false;          // the right hand met something on its way down (guarded reach)
  double reach_contact_deviation = 0.0;  // [m] largest measured-to-commanded distance of the right hand on its way down
  // [m] plan frame: the right hand as commanded in the last kReachRecent ticks, newest
  // first (the guard compares the measured hand with each: feedback a few ticks old, as
  // over CAN, is no contact)
  static constexpr int kReachRecent = 4;
  double reach_recent[kReachRecent][3] = {};
  int reach_recent_count = 0;
  double via[3] = {};                  // [m] plan frame: above the drawer front, the right hand's way in and out
  double way_out[3] = {};              // [m] plan frame: in front of the drawer front, where the right hand leaves to
  double left_release[3] = {}, left_exit[3] = {};  // [m] plan frame: the left hand at the release, and where it backs off to
  double reach_end[3] = {};            // [m] plan frame: the right hand's target at the end of the reach
  bool return_started = false;         // returning: the joint-space return began (after the lift)
  std::uint32_t return_start_tick = 0; // state tick at which it began
  double grasp_anchor[3] = {};         // [m] plan frame: the measured left hand when the gripper closed
  // [rad] the left arm's commanded joints when the gripper closed: its priority-3 posture
  // while it holds the handle (docs/control.md "Reach")
  double grasp_arm[ik::kArmTaskJoints] = {};
  double hand_target[2][3] = {};
  double gripper_target[2] = {0.0, 0.0};
  double gripper_open[2] = {0.0, 0.0};  // [rad] gripper angles at start
  // return to half-sitting
  double return_from[capacity::kMaxJoints] = {};
  double upper_last[capacity::kMaxJoints] = {};  // last upper-body posture of the walk/reach
  // per-tick outputs
  ik::IkStatus ik_status = ik::IkStatus::ok;
  wpg::WpgStatus wpg_status = wpg::WpgStatus::ok;
  filter::FilterStatus filter_status = filter::FilterStatus::ok;
  int steps_completed = 0;
  bool initialized = false;
};

// Starts standing in half-sitting at the measured posture's stance (odometry origin).
Status start(const WalkingModel& m, WalkingData& d, const hal::SensorFrame& sensors);
// Validates a goal (pelvis frame at arrival) and plans or re-plans. Returns the refusal
// (none: accepted); a refused goal leaves the robot doing what it did.
GoalRefusal submit_goal(const WalkingModel& m, WalkingData& d, const hal::Goal& goal);
// One 5 ms tick: joint targets into `out` (always finite).
Status tick(const WalkingModel& m, WalkingData& d, const hal::SensorFrame& sensors, hal::JointCommand& out);
// Fault: hold the last targets, drives disabled.
void stop(WalkingData& d);
// The ZMP measured by the ankle F/T sensors of `sensors` (docs/control.md "Measured ZMP"),
// in the odometry frame and in the pelvis frame (origin the pelvis' ground projection, x
// along its heading), [m], on the odometry of the last tick. false: no foot loaded (or no
// sensor frames in the model, or a non-finite wrench).
bool measured_zmp(const WalkingModel& m, const WalkingData& d, const hal::SensorFrame& sensors, double zmp_odometry[2],
                  double zmp_pelvis[2]);

}  // namespace walkreach::control
