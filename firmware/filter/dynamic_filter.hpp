// Dynamic filter of the walking pattern (paper Sec. 3.4, control architecture item 2;
// Kajita et al. 2003, Sec. IV, "multibody model and preview control as a second stage";
// docs/filter.md has the method, the choices and the measured figures).
//
// The WPG plans with the cart-table (LIPM) model, which ignores the inertia of the swinging
// legs and of the upper body. Over a preview window the filter
//   1. evaluates the full-body motion the IK would produce from the WPG's predicted CoM
//      and feet and the primitives' upper body (firmware/wpg/wpg_preview.hpp,
//      firmware/ik/ik.hpp),
//   2. computes its multibody ZMP by inverse dynamics (firmware/model/zmp.hpp) with
//      velocities and accelerations from central differences of three IK solutions
//      (base orientation differenced on SO(3)),
//   3. feeds the ZMP error e = z_ref - z_multibody through Kajita preview control
//      (firmware/filter/preview_control.hpp): the servo's cart-table ZMP tracks e, so its
//      state is the CoM correction dc whose cart-table ZMP shift dc - (z_c/g) ddc cancels
//      the error to first order: one Newton-like step on z_multibody(c + dc) = z_ref.
//      More iterations re-evaluate the window at the correction the servo predicts and
//      re-linearize the error there (a chord method, docs/filter.md "Iterations").
// The correction is added to the WPG's CoM before the IK of the current tick.
//
// Window. Samples lie on a grid of absolute ticks (every sampling_ticks control periods);
// the window spans [now, now + window]. With reuse (the default) a grid sample is
// evaluated once, when it enters the window at its far end, from the WPG solution of that
// tick, and kept while it slides to the present: one new sample per tick at the default
// 5 ms grid (three IK solves and one RNEA). After init or a reset the window fills from the
// present outward, 1 + fill_per_tick samples per tick; samples not evaluated count as zero
// error. Without reuse every grid sample of the window is re-evaluated every tick from the
// current solution (the reference the reuse is measured against, docs/filter.md "Reuse").
// Between grid samples the error is linearly interpolated to the control period, at which
// the servo runs (one step per tick, so its state, the correction, is continuous in
// position, velocity and acceleration).
//
// Modes: off (zero correction, nothing evaluated); legs (the upper body frozen inside the
// filter: every sample uses the current tick's posture and no hand task, so only the legs
// and the waist move); full (the upper body as the primitives command it over the window).
//
// Model / Data split as in firmware/model and firmware/wpg: FilterModel is constant after init_model(); FilterData
// holds the window, the servo state and every workspace. No heap; every loop bounded.
// Frames and units: world frame, z up; [m], [s], [rad].
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "firmware/common/capacity.hpp"
#include "firmware/filter/preview_control.hpp"
#include "firmware/ik/ik.hpp"
#include "firmware/model/model.hpp"
#include "firmware/wpg/wpg.hpp"
#include "firmware/wpg/wpg_preview.hpp"

namespace walkreach::filter {

inline constexpr int kMaxWindowTicks = capacity::kPreviewControlSamples;  // 1.6 s at 5 ms
inline constexpr int kMaxSamplingTicks = 8;  // grid spacing bound (jrl-walkgen: 7 x 5 ms)
inline constexpr int kMaxFdTicks = 4;        // finite-difference step bound
inline constexpr int kMaxIterations = 4;     // Newton-like steps
// Grid samples in one window: [floor(n), ceil(n + K)] on the grid.
inline constexpr int kWindowRing = kMaxWindowTicks + 2;
// Ticks of the window plus what the last grid sample and its finite differences reach.
inline constexpr int kWindowSpan = kMaxWindowTicks + kMaxSamplingTicks + kMaxFdTicks + 1;

enum class FilterMode : std::uint8_t { off = 0, legs = 1, full = 2 };
constexpr const char* name(FilterMode m) {
  switch (m) {
    case FilterMode::off: return "off";
    case FilterMode::legs: return "legs";
    case FilterMode::full: return "full";
  }
  return "unknown";
}

// Outcome of a tick, most severe first where several apply. Numbers are stable; append new
// values at the end.
enum class [[nodiscard]] FilterStatus : std::uint8_t {
  ok = 0,
  invalid_input = 1,       // NaN / infinity in the WPG prediction, the upper body or a ZMP, a
                           // missing input, an IK refusing its input: zero correction, the
                           // window and the servo reset (rebuilt from the next valid tick)
  no_support = 2,          // a sample without vertical ground reaction: its error taken as 0
  ik_inexact = 3,          // a sample's IK was not exact (reach, limits, CoM loop): used as is
  correction_limited = 4,  // the correction reached max_correction on an axis (clamped)
  not_initialized = 5,     // init_model / init not done (or failed)
  invalid_config = 6,      // init_model refused the configuration
};
constexpr const char* name(FilterStatus s) {
  switch (s) {
    case FilterStatus::ok: return "ok";
    case FilterStatus::invalid_input: return "invalid_input";
    case FilterStatus::no_support: return "no_support";
    case FilterStatus::ik_inexact: return "ik_inexact";
    case FilterStatus::correction_limited: return "correction_limited";
    case FilterStatus::not_initialized: return "not_initialized";
    case FilterStatus::invalid_config: return "invalid_config";
  }
  return "unknown";
}

struct FilterConfig {
  FilterMode mode = FilterMode::full;
  double control_period = 0.005;  // [s] tick; the servo's sampling
  double window = 0.7;            // [s] preview window (jrl-walkgen's 0.7 s), <= 1.6 s
  int sampling_ticks = 1;         // grid spacing in ticks (1: 5 ms, one new sample per tick; 7: 35 ms)
  int fd_ticks = 1;               // central-difference step h in ticks
  bool reuse = true;              // sliding window; false: every sample re-evaluated every tick
  int fill_per_tick = 4;          // reuse: extra samples a tick may evaluate while the window fills
  int iterations = 1;             // Newton-like steps (<= kMaxIterations); each one more re-evaluates
                                  // the whole corrected window every tick
  double com_height = 0.814;      // [m] z_c of the cart-table model (the WPG's)
  double gravity = 9.81;          // [m/s^2]
  double qe = 1.0;                // preview weights (jrl-walkgen's filter: Q = 1, R = 1e-5)
  double r = 1e-5;
  double max_correction = 0.05;   // [m] per axis
  double ground_height = 0.0;     // [m] plane of the multibody ZMP
};

struct FilterModel {
  FilterConfig config;
  PreviewGains gains;                 // dt = control_period, N_L = window_ticks
  const model::Model* model = nullptr;  // must outlive the FilterModel
  const ik::IkModel* ik = nullptr;      // idem; built on the same model
  int window_ticks = 0;               // K = window / control_period
  bool valid = false;
};

// Validates the configuration (ranges, capacities, an IK model built on `model`) and
// computes the preview gains, or takes `gains` (e.g. from a table of kind preview_gains,
// load_preview_table()) if given: they must match control_period, com_height, gravity
// and cover the window.
FilterStatus init_model(const FilterConfig& config, const model::Model& model, const ik::IkModel& ik,
                        FilterModel& out, const PreviewGains* gains = nullptr);

// The upper body and the waist at one time of the window, from the motion primitives.
struct UpperBodyTargets {
  double posture[model::kMaxJoints] = {};  // [rad] n_joints angles, model order (ik::IkTargets::posture)
  double waist_z = 0.0;                    // [m] base height, world
  // Base orientation relative to the WPG's trunk yaw: waist_R = Rz(trunk_yaw) * waist_tilt.
  Eigen::Matrix3d waist_tilt = Eigen::Matrix3d::Identity();
  bool left_hand_active = false, right_hand_active = false;
  Eigen::Vector3d left_hand = Eigen::Vector3d::Zero();   // [m] world
  Eigen::Vector3d right_hand = Eigen::Vector3d::Zero();  // [m] world
  // the hands' pointing tasks (ik::IkTargets::right_hand_pointing): unit axes, world
  bool left_hand_pointing = false, right_hand_pointing = false;
  Eigen::Vector3d left_hand_axis = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d right_hand_axis = -Eigen::Vector3d::UnitZ();
};
// Where the upper body over the window comes from (a plain function pointer: no heap).
// `sample` fills the targets at t_ahead >= 0 seconds after the current tick and returns
// false if it cannot (then the tick is invalid_input).
struct UpperBodySource {
  bool (*sample)(const void* context, double t_ahead, UpperBodyTargets& out) = nullptr;
  const void* context = nullptr;
};

struct FilterInput {
  const wpg::WpgModel* wpg_model = nullptr;  // the WPG after this tick's wpg::tick()
  const wpg::WpgData* wpg_data = nullptr;
  UpperBodySource upper;
};

struct FilterOutput {
  double com_correction[2] = {};  // [m] world x, y: add to the WPG CoM before this tick's IK
  double zmp_multibody[2] = {};   // [m] multibody ZMP of the uncorrected motion at the current sample
  double zmp_reference[2] = {};   // [m] the WPG's (cart-table) ZMP there
  double zmp_error[2] = {};       // [m] reference - multibody (the servo's reference now)
  bool zmp_valid = false;         // false: mode off, or no evaluated sample yet
  int samples_evaluated = 0;      // window samples evaluated this tick (3 IK + 1 RNEA each)
  ik::IkStatus ik_status = ik::IkStatus::ok;  // most severe IK status this tick
};

// One grid sample of the window (iteration 0: the motion without correction).
struct WindowSample {
  std::int64_t tick = -1;         // absolute tick of the sample; -1: empty
  double error[2] = {};           // [m] z_ref - z_multibody
  double zmp_multibody[2] = {};   // [m]
  double zmp_reference[2] = {};   // [m]
  bool evaluated = false;         // false: held from its neighbour (after init / reset)
};

struct FilterData {
  // ---- state ------------------------------------------------------------------------------
  std::int64_t tick = 0;                      // absolute tick of the current sample
  WindowSample ring[kWindowRing];             // grid sample g at index (g / sampling_ticks) % kWindowRing
  PreviewAxis servo[2];                       // correction per axis [m, m/s, m/s^2], error sum
  model::ConfigVector q_seed = model::ConfigVector::Zero();  // seed of the next IK solve
  bool initialized = false;

  // ---- per-tick workspaces ---------------------------------------------------------------
  double reference[2][kWindowSpan + kMaxWindowTicks] = {};  // servo reference at ticks n + j [m]
  double linearized[2][kWindowRing] = {};  // iterations: error linearized per grid sample [m]
  double predicted[2][kWindowSpan] = {};   // iterations: predicted correction at ticks n + j [m]
  double predicted_zmp[2][kWindowSpan] = {};  // and its cart-table ZMP, L dc [m]
  model::ConfigVector q_chain = model::ConfigVector::Zero();  // IK seed along an iteration
  UpperBodyTargets current_upper;          // upper body of the current tick
  UpperBodyTargets upper;                  // scratch
  wpg::WpgSample wpg_sample;               // scratch
  ik::IkTargets targets;
  ik::IkData ik_data;
  model::Data model_data;
  model::ConfigVector q[3];                // configurations at tau - h, tau, tau + h
  model::TangentVector v = model::TangentVector::Zero(), a = model::TangentVector::Zero();
};

// Starts with an empty window and a zero correction; the IK seed is the model's
// half-sitting configuration.
FilterStatus init(const FilterModel& model, FilterData& data);
// Empties the window and zeroes the servo (the next tick refills the window).
void reset(const FilterModel& model, FilterData& data);

// One control tick: evaluates the window samples due, runs the preview servo one step and
// writes the correction for the current sample. Call after wpg::tick() of the same tick.
FilterStatus tick(const FilterModel& model, FilterData& data, const FilterInput& input, FilterOutput& out);

// ---- building blocks (pure; tests and tools use them) ------------------------------------

// Velocity and acceleration at the middle of three configurations h apart, second-order
// central differences in the conventions of firmware/model/model.hpp: joints plainly; the
// base orientation on SO(3), phi_+- = log(R_0' R_+-), omega = (phi_+ - phi_-) / 2h,
// d omega/dt = (phi_+ + phi_-) / h^2 (base frame); the base linear velocity R_0' dp/dt and
// its derivative in the base frame, R_0' d2p/dt2 - omega x v.
void central_differences(const model::Model& model, const model::ConfigVector& q_minus, const model::ConfigVector& q0,
                         const model::ConfigVector& q_plus, double h, model::TangentVector& v, model::TangentVector& a);

// IK targets of one window sample: soles from the WPG's feet (sole centre, yaw), CoM x, y
// from the WPG plus the correction (dx, dy), waist from the upper body and the trunk yaw.
void make_targets(const wpg::WpgSample& wpg, const UpperBodyTargets& upper, double dx, double dy,
                  ik::IkTargets& out);

}  // namespace walkreach::filter
