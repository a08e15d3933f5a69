// Walking pattern generator: linear MPC with velocity reference and automatic footstep
// placement (Herdt, Diedam, Wieber, Dimitrov, Mombaur, Diehl 2010, "Online walking
// motion generation with automatic foot step placement", Advanced Robotics 24), as used by
// the seed paper's control architecture (Sec. 3.4; Naveau et al. 2017 for the variant
// with foot orientation). docs/wpg.md has the formulation; summary:
//
//   * LIPM with jerk input per horizontal axis (firmware/wpg/lipm.hpp), N = 16 samples of
//     T = 0.1 s from the current time; the QP is re-solved every 5 ms control tick.
//   * Decision variables per axis: the jerks and the positions of the 2 previewed
//     footsteps (Herdt eq. 9). The first sampling interval is split at the next control
//     tick (see kJerks), so 2 x (17 + 2) = 38 variables instead of Herdt's 36.
//   * Cost (Herdt eq. 11): alpha/2 |V - V_ref|^2 + beta/2 |Z - Z_centre|^2 + gamma/2 |J|^2,
//     plus eps/2 |F - F_nominal|^2 (keeps the Hessian definite when a previewed footstep
//     covers no sample).
//   * Constraints: ZMP inside the rotated support rectangle at every sample (in a future
//     double support the rectangle of the foot still carrying the weight, and the ZMP at
//     the end of every double support inside the new support foot: together a
//     conservative subset of the two-feet hull, consistent with the real schedule), the
//     ZMP at the next tick (t + 5 ms) inside the true support polygon (the hull of both
//     feet in double support), each previewed footstep inside the reachable region of the
//     previous support foot, and equalities for frozen / closing footsteps.
//   * Terminal constraint: the capture point (DCM) at the end of the horizon within a box
//     around the one of the gait continuing beyond the horizon with nominal steps at the
//     reference velocity (the "tail" of Scianca et al. 2020, "MPC for humanoid gait
//     generation: stability and feasibility", IEEE T-RO): keeps the receding-horizon
//     problem recursively feasible and removes the slow-down at the end of the horizon.
//   * Foot yaw is previewed outside the QP from omega_ref (Herdt Sec. IV), with the
//     inter-foot (hip-yaw) limit.
//
// Model / Data split (as firmware/model/model.hpp): WpgModel is constant after init (from
// WpgConfig or a table of kind wpg): everything that depends only on T, N, the CoM height
// and the weights is computed there. WpgData holds the state and every per-tick buffer.
//
// Frames and units: world frame, x forward, y left, z up; [m], [s], [rad]. Velocity
// references are in the trunk frame (yaw psi).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/common/foot.hpp"
#include "firmware/common/status.hpp"
#include "firmware/qp/dense_qp.hpp"
#include "firmware/wpg/lipm.hpp"
#include "firmware/wpg/support_polygon.hpp"
#include "firmware/wpg/swing.hpp"

namespace walkreach::wpg {

inline constexpr int kHorizon = capacity::kMpcHorizon;           // N
inline constexpr int kPreviewSteps = capacity::kMpcPreviewSteps;  // previewed footsteps
static_assert(kPreviewSteps == 2, "the footstep schedule below previews exactly two steps");
// Jerk intervals per axis: [0, dt) (the next control tick), [dt, T), then N - 1 of T; the
// samples are at their ends: dt, T, 2T, ..., NT. Splitting the first interval decouples the
// ZMP of the next tick (constrained in the true support polygon) from the first sample.
inline constexpr int kJerks = kHorizon + 1;
inline constexpr int kAxisVariables = kJerks + kPreviewSteps;  // per axis: jerks, footsteps
inline constexpr int kQpVariables = 2 * kAxisVariables;        // 38
// Rows: the next-tick polygon (up to 8 edges); per sample 4 edges, or up to 8 for the
// two-feet hull of the current double support (at most kHorizon/2 samples: the start
// double support is validated to be <= N T / 2); 4 for the ZMP at the end of each double
// support in the horizon; 4 per reachable region; 2 per equality footstep; 4 for the
// terminal capture-point box.
inline constexpr int kQpConstraints = ConvexPolygon::kMaxEdges + ConvexPolygon::kMaxEdges * (kHorizon / 2) +
                                      4 * (kHorizon / 2) + 4 * (kPreviewSteps + 1) + 4 * kPreviewSteps +
                                      2 * kPreviewSteps + 4;
static_assert(kQpVariables <= capacity::kQpMaxVariables && kQpConstraints <= capacity::kQpMaxConstraints,
              "WPG QP beyond the solver capacities");
// Per-axis row shapes: ZMP at the N samples, at the next tick, at the end of the current
// double support, footstep i relative to footstep i-1.
inline constexpr int kRowTemplates = kJerks + (kPreviewSteps + 1) + kPreviewSteps + 1;
inline constexpr int kTemplateNextTick = 0;                                // ZMP at sample k: template k
inline constexpr int kTemplateSupportSwitch = kJerks;                       // + i for step current + i
inline constexpr int kTemplateFootstep = kJerks + kPreviewSteps + 1;        // + i - 1 for footstep i
inline constexpr int kTemplateTerminal = kTemplateFootstep + kPreviewSteps;

using WpgQpSolver = qp::DenseQpSolver<kQpVariables, kQpConstraints>;

enum class [[nodiscard]] WpgStatus : std::uint8_t {
  ok = 0,
  qp_fallback = 1,         // QP failed this tick: last feasible plan kept, velocity reduced
  fallback_exhausted = 2,  // the kept plan ran out: CoM acceleration damped
  invalid_input = 3,       // NaN / infinite reference: treated as zero velocity
  invalid_config = 4,
  not_initialized = 5,
};
constexpr const char* name(WpgStatus s) {
  switch (s) {
    case WpgStatus::ok: return "ok";
    case WpgStatus::qp_fallback: return "qp_fallback";
    case WpgStatus::fallback_exhausted: return "fallback_exhausted";
    case WpgStatus::invalid_input: return "invalid_input";
    case WpgStatus::invalid_config: return "invalid_config";
    case WpgStatus::not_initialized: return "not_initialized";
  }
  return "unknown";
}

enum class SupportPhase : std::uint8_t { double_support = 0, left_support = 1, right_support = 2 };
constexpr const char* name(SupportPhase p) {
  switch (p) {
    case SupportPhase::double_support: return "double_support";
    case SupportPhase::left_support: return "left_support";
    case SupportPhase::right_support: return "right_support";
  }
  return "unknown";
}
enum class GaitState : std::uint8_t { standing = 0, walking = 1 };

// Sole-centre pose, world frame.
struct FootPose {
  double x = 0.0, y = 0.0, z = 0.0;  // [m]
  double yaw = 0.0;                  // [rad]
};

struct WpgConfig {
  // Timing (Herdt 2010 / jrl-walkgen for HRP-2).
  double sample_period = 0.1;           // T [s]
  double control_period = 0.005;        // [s] tick
  double single_support = 0.7;          // [s]
  double double_support = 0.1;          // [s], <= sample_period
  double start_double_support = 0.4;    // [s] first step from standstill (starts in DS)
  // Model.
  double com_height = 0.814;            // [m] LIPM height (jrl-walkgen HRP-2; replace by the model's)
  double gravity = 9.81;                // [m/s^2]
  // Weights (jrl-walkgen: alpha 1, beta 1e-6, gamma 1e-5).
  double alpha = 1.0;                   // velocity tracking
  double beta = 1e-6;                   // ZMP centring
  double gamma = 1e-5;                  // jerk
  double footstep_regularization = 1e-6;  // eps, toward the nominal footstep
  // Feet (HRP-2 sole 0.2172 x 0.1380 m, docs/model.md "Sources").
  double foot_length = 0.2172;          // [m]
  double foot_width = 0.1380;           // [m]
  double zmp_margin = 0.01;             // [m] security margin inside the sole
  double feet_distance = 0.19;          // [m] lateral distance of the sole centres at rest
  // Reachable region of the next foot, in the support-foot frame; y toward the swing side.
  double step_x_min = -0.25, step_x_max = 0.45;  // [m]
  double step_y_min = 0.16, step_y_max = 0.36;   // [m]
  double max_interfoot_yaw = 0.4;       // [rad] |yaw(new) - yaw(support)| (hip-yaw limit)
  double hip_yaw_limit = 0.5;           // [rad] |trunk yaw - foot yaw|
  // Swing.
  double step_height = 0.05;            // [m]
  double footstep_freeze_time = 0.05;   // [s] landing point fixed for the last part of the swing
  double terminal_box = 0.02;           // [m] half size of the terminal capture-point box
  // The velocity term tracks the CoM velocity averaged over this window (0: two step
  // periods, one gait cycle), (p(t_k) - p(t_k - W)) / W, against the reference averaged
  // over the same window (past references recorded), instead of the instantaneous
  // velocity of Herdt eq. 11: the instantaneous form also penalizes the CoM's natural
  // oscillation within the gait cycle and gives up mean velocity to reduce it (sideways
  // walking reached half of the reference). Averaging in the spirit of Naveau et al. 2017.
  double velocity_window = 0.0;  // [s], <= N T
  // References and fallback.
  double max_velocity = 0.6;            // [m/s] |v_ref| clamp
  double max_yaw_rate = 0.6;            // [rad/s]
  // Rate limits on the references: a step in v_ref from rest to 0.5 m/s cannot be met by the
  // first, long step from standstill (its landing point is bounded by the reachable region).
  double max_reference_acceleration = 0.5;  // [m/s^2]
  double max_yaw_acceleration = 1.0;        // [rad/s^2]
  double fallback_velocity_scale = 0.5; // velocity reference multiplied by this on a QP failure
  double velocity_scale_recovery = 0.02;  // per tick, back toward 1 after a success
  int qp_max_iterations = 200;
};

// Constant after init(): configuration and everything that depends only on T, N, the CoM
// height and the weights.
struct WpgModel {
  WpgConfig config;
  CondensedLipm<kJerks> lipm;  // samples dt, T, ..., NT (row 0: next tick)
  // Cost terms over the samples T..NT (rows 1..N; Herdt eq. 11 with the velocity averaged
  // over one step period, see WpgConfig::velocity_window):
  //   mean velocity at sample k: Vbar_k = (Av_k J + Avs_k c - past_k) / W
  Eigen::Matrix<double, kHorizon, kJerks> Av;
  Eigen::Matrix<double, kHorizon, 3> Avs;
  Eigen::Matrix<double, kJerks, kJerks> Qjj;      // alpha Av'Av / W^2 + beta Pzu'Pzu + gamma diag(dt_k / T)
  Eigen::Matrix<double, kJerks, kHorizon> aAvT;   // alpha Av' / W
  Eigen::Matrix<double, kJerks, kHorizon> bPzuT;  // beta Pzu'
  Eigen::Matrix<double, kJerks, 3> Gs;            // alpha Av'Avs / W^2 + beta Pzu'Pzs
  int window_samples = 8;                         // velocity window in samples
  double window = 0.8;                            // [s]
  Mat3 A_tick;                                    // transition over one control period
  Vec3 B_tick;
  double step_period = 0.8;                           // [s] single + double support
  bool valid = false;
};

// Validates the configuration and precomputes the model. Status::invalid_argument names
// nothing more specific: the config is checked field by field in wpg.cpp.
Status init_model(const WpgConfig& config, WpgModel& model);
// The checks of init_model() alone.
Status check_config(const WpgConfig& config);

// Fixed footsteps (docs/wpg.md "Fixed footsteps"): landing points given by the caller, a
// step planner's, instead of chosen by the QP. Each is the sole centre of the support foot
// of absolute step `step` (the landing that ends step `step - 1`; WpgData::step counts the
// steps since init), world frame. A fixed footstep becomes an equality on its footstep
// variable while it is previewed, moved into the reachable region of the footstep before
// it if it lies outside (WpgOutput::fixed_clamp says by how much); the CoM is still
// optimized (jerks, velocity and ZMP terms), so the QP keeps its shape and its constraints.
struct FixedFootstep {
  int step = 0;
  Foot foot = Foot::right;
  double x = 0.0, y = 0.0;  // [m]
};
inline constexpr int kMaxFixedFootsteps = 2 * capacity::kMaxPlannedSteps;
struct FootstepPlan {
  int count = 0;  // steps[0..count): strictly increasing `step`, alternating feet
  FixedFootstep steps[kMaxFixedFootsteps];
  // The last fixed footstep is the closing step: the walk stops on it (request_stop's
  // closing step, beside the footstep before it at feet_distance, whatever its x and y).
  bool close_on_last = false;
};

struct WpgInput {
  double vx = 0.0, vy = 0.0;  // [m/s] CoM velocity reference, trunk frame
  double omega = 0.0;         // [rad/s] yaw-rate reference
};

struct WpgOutput {
  double time = 0.0;                      // [s] since init
  double com_pos[3] = {}, com_vel[3] = {}, com_acc[3] = {};  // world [m, m/s, m/s^2]; z constant
  double zmp[2] = {};                     // [m] reference ZMP (cart-table) at this sample
  FootPose left, right;                   // [m, rad]
  SupportPhase phase = SupportPhase::double_support;
  GaitState gait = GaitState::standing;
  int step_index = 0;                     // steps completed since init
  double trunk_yaw = 0.0;                 // [rad]
  FootPose planned[kPreviewSteps];        // previewed landing points (z = 0)
  qp::QpStatus qp_status = qp::QpStatus::not_solved;
  int qp_iterations = 0;
  double velocity_scale = 1.0;
  int fixed_footsteps = 0;   // previewed footsteps fixed by the FootstepPlan this tick (0..2)
  double fixed_clamp = 0.0;  // [m] largest move of a fixed footstep into its reachable region
};

// One constraint row of the condensed QP: per-axis template r (see WpgData::templates)
// weighted by the horizontal normal (nx, ny):  nx r'X_x + ny r'X_y <= b  (= b if equality).
struct WpgRow {
  int templ = 0;
  double nx = 0.0, ny = 0.0;
  double b = 0.0;
  std::uint32_t tag = 0;  // stable identity across ticks for the warm start
};

// The per-axis Hessian of a tick and its Cholesky factor depend, besides the model, only
// on the gait schedule over the preview window: which samples are standing (the jerk
// block) and the weight of each previewed footstep in the ZMP centre of each sample,
// WpgData::zweight (the footstep rows and columns). They are cached per schedule phase
// (docs/wpg.md "1.1 Incremental build"), keyed by exactly those inputs compared bit for
// bit, so that a hit gives what a rebuild would give. The jerk block of the factor depends
// on the jerk block of the Hessian alone (a Cholesky factor is built column by column), so
// it is kept once per set of standing samples, not per phase.
struct HessianPhase {
  bool used = false;
  std::uint32_t still = 0;                                  // key: bit k, sample k + 1 standing
  Eigen::Matrix<double, kHorizon, kPreviewSteps> zweight;   // key: footstep weights
  Eigen::Matrix<double, kAxisVariables, kPreviewSteps> h_footsteps;  // H columns of F1, F2
  Eigen::Matrix<double, kPreviewSteps, kAxisVariables> l_footsteps;  // L rows of F1, F2
};
struct HessianJerkBlock {
  bool used = false;
  std::uint32_t still = 0;  // key
  Eigen::Matrix<double, kJerks, kJerks> h, l;
};
struct HessianCache {
  // One slot per control tick of the step cycle (the slot is the tick of the step; the key
  // decides a hit); the standing phase has the last slot.
  static constexpr int kPhases = capacity::kWpgHessianPhases;
  static constexpr int kJerkBlocks = capacity::kWpgHessianJerkBlocks;
  bool enabled = true;  // false: rebuilt every tick (kept by init(); tests compare both)
  HessianPhase phases[kPhases];
  HessianJerkBlock jerk_blocks[kJerkBlocks];
  int next_jerk_block = 0;             // replaced next (first in, first out)
  std::uint64_t hits = 0, misses = 0;  // since init()
};

struct WpgData {
  // ---- state -----------------------------------------------------------------------------
  Vec3 cx = Vec3::Zero(), cy = Vec3::Zero();  // CoM state per axis [m, m/s, m/s^2]
  double time = 0.0;                          // [s]
  GaitState gait = GaitState::standing;
  int step = 0;                // current step (absolute)
  double tau = 0.0;            // [s] time in the current step
  double ds_current = 0.1;     // [s] double-support duration of the current step
  Foot support = Foot::left;   // support foot of the current step (single support)
  FootPose feet[2];            // ground poses, feet[index(Foot)] (the swing foot: its lift-off pose)
  SwingAxis swing_x, swing_y, swing_yaw;  // swing foot state during single support
  double swing_z = 0.0;
  double target_x[kPreviewSteps] = {}, target_y[kPreviewSteps] = {}, target_yaw[kPreviewSteps] = {};
  bool target_frozen = false;  // landing of the current swing fixed
  int closing_step = -1;       // absolute step at which the feet are side by side, -1: none
  int stop_request = -1;       // pending request_stop(k)
  bool start_request = false;
  double trunk_yaw = 0.0;      // [rad]
  ConvexPolygon double_support_hull;  // hull of the two feet on the ground (DS / standing)
  double velocity_scale = 1.0;
  FootstepPlan fixed;          // fixed footsteps (set_footstep_plan), empty: the QP places them
  bool fixed_close_pending = false;  // close_on_last to be applied once walking
  bool closing_from_plan = false;    // closing_step was set by a plan's close_on_last
  bool start_swing_given = false;    // request_start(data, foot)
  Foot start_swing = Foot::right;
  std::uint8_t fixed_mask = 0;       // this tick: bit i - 1, footstep F_i fixed
  double fixed_clamp = 0.0;          // this tick [m]
  double ref_vx = 0.0, ref_vy = 0.0, ref_omega = 0.0;  // rate-limited references (trunk frame)
  // CoM positions of the past ticks (ring buffer), for the windowed velocity.  [m]
  static constexpr int kHistory = 2 * capacity::kPreviewControlSamples + 1;
  double history_x[kHistory] = {}, history_y[kHistory] = {};
  double ref_history_x[kHistory] = {}, ref_history_y[kHistory] = {};  // world reference [m/s]
  int history_head = 0;  // index of the current position

  // ---- per-tick QP ----------------------------------------------------------------------
  Eigen::Matrix<double, kAxisVariables, kAxisVariables> H;  // per-axis Hessian (same for x, y)
  Eigen::Matrix<double, kAxisVariables, kAxisVariables> L;  // its Cholesky factor
  HessianCache hessian_cache;                               // H and L per schedule phase
  Eigen::Matrix<double, kAxisVariables, 1> gx, gy;          // per-axis gradients
  Eigen::Matrix<double, kRowTemplates, kAxisVariables, Eigen::RowMajor> templates;   // r
  Eigen::Matrix<double, kRowTemplates, kAxisVariables, Eigen::RowMajor> templates_l; // L^-1 r
  WpgRow rows[kQpConstraints];
  int row_count = 0, eq_count = 0;
  Eigen::Matrix<double, kHorizon, 2> vref;     // per-sample velocity reference, world
  Eigen::Matrix<double, kHorizon, 2> zcentre;  // known part of the ZMP centre
  Eigen::Matrix<double, kHorizon, kPreviewSteps> zweight;  // weight of footstep j in the centre
  double foot_yaw[kPreviewSteps + 1] = {};     // previewed yaw of S, F1, F2
  Foot foot_of[kPreviewSteps + 1] = {};        // which foot is S, F1, F2
  WpgQpSolver solver;
  Eigen::Matrix<double, kQpVariables, 1> solution;  // [X_x; X_y], X = [jerks (kJerks); footsteps]
  std::uint32_t active_tags[kQpVariables] = {};
  int active_tag_count = 0;
  int warm_rows[kQpVariables] = {};  // warm-start guess given to the solver this tick
  int warm_count = 0;
  // Fallback: last feasible plan.
  Eigen::Matrix<double, kQpVariables, 1> plan;
  double plan_age = 1e9;  // [s] since the plan was computed
  bool plan_valid = false;
  qp::QpStatus last_qp_status = qp::QpStatus::not_solved;
  bool initialized = false;
};

// Starts standing: feet as given (z = 0), CoM at rest above their midpoint.
Status init(const WpgModel& model, WpgData& data, const FootPose& left, const FootPose& right);
// Default stance: sole centres at (0, +-feet_distance/2).
Status init(const WpgModel& model, WpgData& data);

// Requests walking from standstill (takes effect at the next tick; ignored when walking).
// The first swing foot is the one on the side of the lateral / turning reference, or the
// one given.
void request_start(WpgData& data);
void request_start(WpgData& data, Foot first_swing);
// Replaces the fixed footsteps (FootstepPlan). invalid_argument, and the plan unchanged,
// if a position is not finite, the count is beyond the capacity, the steps do not
// increase or the feet do not alternate. With close_on_last the walk's closing step becomes
// the last one, unless that landing is already frozen or past (then the stop comes at
// the next possible step, as request_stop(data, 0)). A closing step set by an earlier
// plan's close_on_last is withdrawn by a plan without it and by clear_footstep_plan(),
// unless its landing is already frozen. A fixed footstep for the other foot than the one
// the schedule lands at that step is not used (WpgOutput::fixed_footsteps stays 0): start
// with request_start(data, plan's first foot).
Status set_footstep_plan(WpgData& data, const FootstepPlan& plan);
void clear_footstep_plan(WpgData& data);
// Requests a stop: `more_steps` normal steps after the current one, then a closing step
// that puts the feet side by side, then standing.
void request_stop(WpgData& data, int more_steps);

// One 5 ms tick: builds and solves the QP, advances the CoM by one control period, moves
// the swing foot and the gait schedule.
WpgStatus tick(const WpgModel& model, WpgData& data, const WpgInput& input, WpgOutput& out);

// The QP of the last tick in the general form, for independent checks (tests, tools):
//   min 1/2 x'Hx + g'x  s.t. A x (=, <=) b, x = [X_x; X_y].
void assemble_qp(const WpgData& data, qp::DenseQpProblem<kQpVariables, kQpConstraints>& out);

// Support polygon (true polygon, no margin) at the current time of `data`.
ConvexPolygon current_support_polygon(const WpgModel& model, const WpgData& data);

}  // namespace walkreach::wpg
