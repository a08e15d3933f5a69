// Prioritized whole-body inverse kinematics of walkreach: the "generalized IK" of the
// paper's control architecture (Sec. 3.4, Fig. 8): feet and CoM at the top priority, the
// upper body below, joint angles out to position-controlled servos. docs/ik.md has the
// design and why; summary:
//
//   Priority 1, exact: both soles 6D, CoM x, y, waist height and waist orientation. The
//     waist (floating base) pose is given except its x, y; each leg is solved in closed
//     form for the current waist (hip yaw-roll-pitch axes intersect, ankle pitch-roll axes
//     intersect; the knee offset lies along the pitch axes, docs/ik.md Sec. 2), and an
//     outer Newton loop moves the waist x, y until the whole-body CoM x, y meets its target
//     (jrl-walkgen's approach), the legs re-solved at every iterate.
//   Priority 2: hand positions (3D, frames RARM_HAND / LARM_HAND) while a hand task is
//     active, optionally with the direction the hand points (2D more: the wrist point on
//     the axis behind the hand), by the arm joints (shoulder to wrist; not the gripper, not the chest):
//     Levenberg-Marquardt steps (Sugihara 2011) on the Jacobian REDUCED by priority 1:
//     moving an arm moves the CoM, which the CoM loop cancels by moving the waist, which
//     moves both hands; the reduced Jacobian contains that coupling, and the waist step
//     is the one that keeps the CoM on target, so the arms never change a priority-1 error.
//     Each arm steps for its own hand (the other arm's effect through the CoM included),
//     so a hand that cannot converge never costs the other one accuracy.
//   Priority 3: posture (the primitives' joint angles) for every joint no higher task
//     uses: chest, head, grippers, the arms without a hand task; and, for an arm with a
//     hand task, as a secondary objective in the exact null space of the hand tasks
//     (IkConfig::posture_iterations steps per solve; over ticks it converges to the
//     posture-nearest arm configuration that meets the hands).
//   Limits: every output joint is inside [lower, upper] of the model (the shoulder rolls'
//     inward limits tightened by IkConfig::shoulder_roll_inward), and with dt > 0
//     within vmax dt of q_prev (position limits win over velocity limits if q_prev is
//     outside them). A clamp on a leg joint makes priority 1 inexact and is reported.
//
// Model / Data split (as firmware/model/model.hpp): IkModel is constant after init_model() (joint and frame
// indices resolved by name, leg geometry read from the model); IkData holds every buffer.
// No heap; every loop bounded by IkConfig.
//
// Frames and units: world frame z up; [m], [rad], [s]. Configuration vectors follow
// firmware/model/model.hpp (base position, base quaternion (x, y, z, w), joints).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "firmware/common/foot.hpp"
#include "firmware/model/model.hpp"

namespace walkreach::ik {

// Side index of the leg, arm and per-side result arrays: the one foot order of the project
// (firmware/common/foot.hpp), so leg[index(stance foot)] is that foot's leg.
inline constexpr int kRight = index(Foot::right);
inline constexpr int kLeft = index(Foot::left);
inline constexpr int kLegJoints = 6;      // hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll
inline constexpr int kArmJoints = 7;      // shoulder pitch, roll, yaw, elbow, wrist yaw, pitch, gripper
inline constexpr int kArmTaskJoints = 6;  // the arm joints that move the hand frame (not the gripper)
inline constexpr int kMaxIterationsBound = 100;  // upper bound of every IkConfig iteration count

// Outcome of init_model() and solve(). Numbers are stable; append new values at the end.
// solve() returns the most severe condition in this order: invalid_model, invalid_input,
// leg_out_of_reach, joint_limit_clamped, velocity_limited, com_not_converged (priority 1
// inexact), hand_not_converged (priority 2 inexact), ok. IkData::events has every one seen.
enum class [[nodiscard]] IkStatus : std::uint8_t {
  ok = 0,
  leg_out_of_reach = 1,     // a sole target beyond the leg's reach: nearest leg pose, foot error > 0
  joint_limit_clamped = 2,  // a leg joint clamped to its position limit: foot error > 0
  velocity_limited = 3,     // a leg joint limited by vmax dt: foot error > 0
  hand_not_converged = 4,   // an active hand task above hand_tolerance (unreachable, limits, iterations)
  com_not_converged = 5,    // CoM x, y above com_tolerance after max_com_iterations
  invalid_input = 6,        // NaN / infinity, a non-rotation, a pointing axis not unit, a bad q_prev or dt: q_out = q_prev
  invalid_model = 7,        // init_model refused the model or config (or solve on such a model)
};
const char* name(IkStatus status);
constexpr std::uint16_t event_bit(IkStatus s) { return static_cast<std::uint16_t>(1u << static_cast<unsigned>(s)); }

struct IkConfig {
  int max_iterations = 12;       // hand-phase iterations (CoM and hands together)
  int posture_iterations = 2;    // of those, the first ones also step the posture (docs/ik.md Sec. 4)
  int max_com_iterations = 12;   // CoM-only iterations (no hand task, or after the hand phase)
  double com_tolerance = 1e-9;   // [m] |CoM_xy - target|
  double hand_tolerance = 1e-6;  // [m] |hand - target|
  double arm_step_tolerance = 1e-9;  // [rad] a smaller task (posture) step: stalled (converged)
  double damping = 1e-3;         // [m] Levenberg-Marquardt bias of the hand steps (Sugihara 2011)
  double max_arm_step = 0.3;     // [rad] largest task step of an arm joint per iteration
  double max_posture_step = 0.1; // [rad] largest posture step of an arm joint per iteration
  double leg_damping = 1e-10;    // [m^2] regularization of the leg Jacobian in the CoM loop's Jacobian
  // [rad] the shoulder roll's furthest angle toward the body (LARM_JOINT1 >= -this, RARM_JOINT1
  // <= this), inside the model's limits: the range in which the upper arm stays off the chest
  // (docs/ik.md "Limits"); infinity: the model's limits
  double shoulder_roll_inward = std::numeric_limits<double>::infinity();
};

// One leg, for the closed form (docs/ik.md Sec. 2). Everything in [m].
struct LegChain {
  int joint[kLegJoints] = {};  // actuated joint indices (model joint j is body j + 1)
  int sole_frame = -1;
  model::Vector3 hip = model::Vector3::Zero();    // hip yaw joint in the base frame
  model::Vector3 thigh = model::Vector3::Zero();  // knee joint in the hip-pitch body frame
  model::Vector3 shank = model::Vector3::Zero();  // ankle joint in the knee body frame
  model::Matrix3 sole_rotation = model::Matrix3::Identity();     // sole frame in the ankle-roll body
  model::Vector3 sole_translation = model::Vector3::Zero();
  // Knee law |r|^2 = knee_c + 2 knee_rho cos(q_knee - knee_phi), r = hip-to-ankle vector.
  double knee_c = 0.0, knee_rho = 0.0, knee_phi = 0.0;
  double knee_branch = 1.0;  // sign of q_knee - knee_phi in half-sitting (which elbow of the knee)
  double ankle_z_sign = -1.0;  // sign of the hip-to-ankle z in the knee-pitch plane (ankle below hip)
  double reach_min = 0.0, reach_max = 0.0;  // [m] |r| range over all knee angles
};

struct ArmChain {
  int joint[kArmTaskJoints] = {};  // the joints that move the hand frame, shoulder to wrist
  int gripper = -1;                // posture only
  int hand_frame = -1;
  double wrist_to_hand = 0.0;      // [m] hand frame to the origin of its body (the wrist point)
};

struct IkModel {
  const model::Model* model = nullptr;  // must outlive the IkModel
  LegChain leg[2];                      // kRight, kLeft
  ArmChain arm[2];
  int chest[2] = {-1, -1};              // CHEST_JOINT0-1 (posture; -1 if the model has none)
  int head[2] = {-1, -1};               // HEAD_JOINT0-1
  bool is_leg_joint[model::kMaxJoints] = {};
  // [rad] the position limits the IK keeps: the model's, the shoulder rolls' inward ones
  // tightened to IkConfig::shoulder_roll_inward
  double lower_limit[model::kMaxJoints] = {};
  double upper_limit[model::kMaxJoints] = {};
  IkConfig config;
  bool valid = false;
};

// Resolves joints and frames by name (RLEG_JOINT0-5, LLEG_JOINT0-5, RARM_JOINT0-6,
// LARM_JOINT0-6, CHEST_JOINT0-1, HEAD_JOINT0-1, RLEG_SOLE, LLEG_SOLE, RARM_HAND,
// LARM_HAND), checks the structure the closed-form leg solution needs (axes z, x, y, y,
// y, x with identity placement rotations; hip and ankle axes intersecting; the sole frame
// on the last leg body) and that each hand frame is moved by exactly six of its arm's
// joints, and reads the leg geometry. invalid_model if any of it fails or the config is
// out of range; then out.valid is false.
IkStatus init_model(const model::Model& model, const IkConfig& config, IkModel& out);

struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // [m] world
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world <- frame, orthonormal to 1e-6
};

struct IkTargets {
  Pose left_sole, right_sole;     // priority 1: LLEG_SOLE / RLEG_SOLE frames
  double com_x = 0.0, com_y = 0.0;  // priority 1: whole-body CoM [m] world
  double waist_z = 0.0;             // priority 1: base (BODY) height [m] world
  Eigen::Matrix3d waist_R = Eigen::Matrix3d::Identity();  // priority 1: base orientation
  bool left_hand_active = false, right_hand_active = false;  // priority 2 on / off
  Eigen::Vector3d left_hand = Eigen::Vector3d::Zero();   // [m] LARM_HAND origin, world
  Eigen::Vector3d right_hand = Eigen::Vector3d::Zero();  // [m] RARM_HAND origin, world
  // Priority 2, with the hand task only: the hand points along the axis (unit, world), i.e.
  // the wrist point (the origin of the hand frame's body, RARM_LINK5 / LARM_LINK5) lies
  // ArmChain::wrist_to_hand behind the hand target along it (docs/ik.md Sec. 4 "Pointing").
  bool left_hand_pointing = false, right_hand_pointing = false;
  Eigen::Vector3d left_hand_axis = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d right_hand_axis = -Eigen::Vector3d::UnitZ();
  const double* posture = nullptr;  // priority 3: n_joints angles [rad], model order (nullptr: q_prev)
};

struct IkData {
  model::Data model_data;  // after solve(): forward kinematics (oR, op) and CoM of q_out; other fields scratch
  model::ConfigVector q = model::ConfigVector::Zero();       // working configuration
  model::ConfigVector q_seed = model::ConfigVector::Zero();  // copy of q_prev (q_out may alias it)
  model::ConfigVector q_saved = model::ConfigVector::Zero(); // before the last hand step (LM acceptance)
  model::Matrix6x J = model::Matrix6x::Zero();               // frame Jacobian scratch
  double lower[model::kMaxJoints] = {};  // this tick's box: position and velocity limits
  double upper[model::kMaxJoints] = {};
  double posture[model::kMaxJoints] = {};  // the posture objective of this tick [rad]
  Eigen::Matrix2d com_waist_jacobian = Eigen::Matrix2d::Identity();  // d CoM_xy / d waist_xy (feet fixed)

  // ---- results of the last solve() ----
  int iterations = 0;      // hand-phase iterations
  int com_iterations = 0;  // CoM-only iterations
  double com_error = 0.0;  // [m] |CoM_xy - target|
  double foot_position_error[2] = {};  // [m] sole origin, kRight / kLeft
  double foot_rotation_error[2] = {};  // [rad] angle of R_target^T R_sole
  double hand_error[2] = {};           // [m] |hand - target| (0 for an inactive hand)
  double hand_axis_error[2] = {};      // [rad] wrist-to-hand direction to the pointing axis (0 without)
  bool leg_reached[2] = {true, true};  // false: that sole target was beyond reach
  std::uint32_t position_clamped = 0;  // bit j: joint j held at a position limit
  std::uint32_t velocity_clamped = 0;  // bit j: joint j held at q_prev +- vmax dt
  std::uint16_t events = 0;            // event_bit() of every condition seen (posture joints included)
};

// One whole-body solve. q_prev: configuration of the previous tick (the seed of every
// unknown and the reference of the velocity limits; must pass model::check_configuration);
// dt [s] (0: no velocity limit). q_out may be the same object as q_prev. On invalid_input
// and invalid_model q_out = q_prev. Otherwise q_out is finite and within the limits, its
// base quaternion is the one of targets.waist_R and its base z is targets.waist_z.
IkStatus solve(const IkModel& m, IkData& d, const IkTargets& t, const model::ConfigVector& q_prev, double dt,
               model::ConfigVector& q_out);

// The closed-form leg solution alone (docs/ik.md Sec. 2), for tests and tools: the six
// joint angles of leg `side` that put its sole frame at `sole` with the base at
// (waist_p, waist_R); angles are wrapped to (-pi, pi], limits not applied. Returns false
// if the target is beyond reach (then the nearest pose along the hip-ankle line).
[[nodiscard]] bool solve_leg(const IkModel& m, int side, const Eigen::Vector3d& waist_p, const Eigen::Matrix3d& waist_R,
               const Pose& sole, double q_leg[kLegJoints]);

}  // namespace walkreach::ik
