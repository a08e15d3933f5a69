// What the three parts of the walking pattern generator share (docs/wpg.md "Code layout"):
//   gait_schedule.cpp  which foot supports the ZMP when, footstep yaw preview, the step cycle;
//   wpg_qp.cpp         the condensed QP of a tick (Herdt eqs. 9-13) and its least-distance form;
//   wpg.cpp            configuration, init and tick() as the sequence of its steps.
// Internal to firmware/wpg: not part of the WPG's interface (wpg.hpp).
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/wpg/wpg.hpp"

namespace walkreach::wpg::internal {

inline constexpr double kTimeEps = 1e-9;  // [s] boundary tolerance of the schedule

inline double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline double side_of(Foot f) { return f == Foot::left ? 1.0 : -1.0; }  // +y for the left foot
inline bool finite(double v) { return std::isfinite(v); }
inline double half_length(const WpgModel& m) { return 0.5 * m.config.foot_length; }
inline double half_width(const WpgModel& m) { return 0.5 * m.config.foot_width; }

// ---- gait schedule (gait_schedule.cpp) ----------------------------------------------------

// What supports the ZMP at a time of the horizon.
struct Support {
  bool known = true;              // known polygon (edges in `polygon`), else a rectangle
  ConvexPolygon polygon;          // known: true polygon without margin
  double wf[kPreviewSteps] = {};  // rectangle centre = (ox, oy) + sum_j wf[j] F_j
  double ox = 0.0, oy = 0.0;      // known part of the rectangle centre [m]
  double yaw = 0.0, hx = 0.0, hy = 0.0;
  int step = 0;                   // absolute step (tags)
  bool moving = true;             // velocity reference applies
};

// Start time of step (current + 1) relative to now [s].
double next_step_start(const WpgModel& m, const WpgData& d);
// Previewed footstep index (relative to the current step) of the closing step; 1000: none.
int closing_offset(const WpgData& d);
// Support at time t from now (t > 0). `first_tick`: the true polygon is wanted at a
// landing instant (the frozen landing point is then known).
void support_at(const WpgModel& m, const WpgData& d, double t, bool first_tick, Support& s);
// Whether the velocity reference applies at time t from now (walking, before the closing step).
bool moving_at(const WpgModel& m, const WpgData& d, double t);
// Previews which foot lands where (yaw) for S, F1, F2 (WpgData::foot_of, foot_yaw).
void preview_feet(const WpgModel& m, WpgData& d, double omega);
// Nominal step of foot `f` relative to the previous support foot, in that foot's frame.
void nominal_step(const WpgModel& m, Foot f, double vx, double vy, double& lx, double& ly);
// Trunk-frame velocity (vx, vy) rotated to the world by the yaw.
void world_velocity(double yaw, double vx, double vy, double& wx, double& wy);
// Hull of the two feet on the ground (WpgData::double_support_hull).
void update_hull(const WpgModel& m, WpgData& d);
// Lift-off of the swing foot of the current step.
void begin_step(const WpgModel& m, WpgData& d);
// Start and stop requests, taken at the beginning of a tick (vy, omega: this tick's
// references, they choose the first swing foot).
void apply_gait_requests(const WpgModel& m, WpgData& d, double vy, double omega);
// The fixed footstep of absolute step `step` if the FootstepPlan has one for that foot.
bool fixed_footstep(const WpgData& d, int step, Foot foot, double& x, double& y);
// Moves (x, y) into the reachable region of foot `foot` from the previous footstep at
// (px, py) with yaw `yaw` (Herdt eq. 14's region); returns the distance moved [m].
double clamp_to_reachable(const WpgModel& m, double px, double py, double yaw, Foot foot, double& x, double& y);
// One control period of the step cycle: swing foot toward its landing point, touch-down,
// next step, standing after the closing step.
void advance_step_cycle(const WpgModel& m, WpgData& d);

// ---- QP (wpg_qp.cpp) ----------------------------------------------------------------------

// Builds the condensed QP of this tick (Herdt eqs. 9-13) into `d`: Hessian and its Cholesky
// factor (from WpgData::hessian_cache when this schedule phase was seen before), gradients,
// row templates and rows. Returns the status of the factorization: the QP cannot be solved
// unless it is ok.
qp::QpStatus build_qp(const WpgModel& m, WpgData& d, double vx, double vy, double omega);
// Condensed least-distance form for the solver (D = A L^-T, u0 = -L^-1 g).
void fill_least_distance(WpgData& d);
// Maps the previous active set (by row tag) onto this tick's rows.
void warm_start(WpgData& d);
// Records the active set of this tick's solution by row tag.
void remember_active_set(WpgData& d);

}  // namespace walkreach::wpg::internal
