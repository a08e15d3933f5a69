// The WPG's predicted trajectory: see wpg_preview.hpp.
#include "firmware/wpg/wpg_preview.hpp"

#include <cmath>

#include "firmware/wpg/wpg_internal.hpp"

namespace walkreach::wpg {
namespace {

using internal::kTimeEps;  // the schedule's boundary tolerance

// Exact integration of one axis over `duration` with constant jerk.
void integrate(double* c, double jerk, double duration) {
  const double t = duration, t2 = t * t;
  c[0] += t * c[1] + 0.5 * t2 * c[2] + t2 * t / 6.0 * jerk;
  c[1] += t * c[2] + 0.5 * t2 * jerk;
  c[2] += t * jerk;
}

// End of jerk interval k of a plan, plan-relative [s]: [0, dt), [dt, T), [T, 2T), ...
double interval_end(const WpgConfig& c, int k) { return k == 0 ? c.control_period : k * c.sample_period; }

// CoM state per axis at t_ahead along the plan; returns false when it had to leave the plan.
bool predict_com(const WpgModel& m, const WpgData& d, double t_ahead, double* cx, double* cy) {
  const WpgConfig& c = m.config;
  constexpr int n = kAxisVariables;
  for (int i = 0; i < 3; ++i) {
    cx[i] = d.cx(i);
    cy[i] = d.cy(i);
  }
  double tau = d.plan_valid ? d.plan_age : 1e9;  // plan-relative time of the current state
  const double until = tau + t_ahead;
  bool on_plan = true;
  if (d.plan_valid) {
    for (int k = 0; k < kJerks && tau < until - kTimeEps; ++k) {
      const double end = interval_end(c, k);
      if (end <= tau + kTimeEps) continue;
      const double stop = end < until ? end : until;
      integrate(cx, d.plan(k), stop - tau);
      integrate(cy, d.plan(n + k), stop - tau);
      tau = stop;
    }
  }
  if (tau < until - kTimeEps) {
    // Beyond the plan: the WPG's fallback, acceleration to zero over one sample period.
    on_plan = false;
    double rest = until - tau;
    const double T = c.sample_period;
    const double jx = -cx[2] / T, jy = -cy[2] / T;
    const double first = rest < T ? rest : T;
    integrate(cx, jx, first);
    integrate(cy, jy, first);
    rest -= first;
    if (rest > 0.0) {
      cx[2] = cy[2] = 0.0;  // exactly zero after T (removes rounding)
      integrate(cx, 0.0, rest);
      integrate(cy, 0.0, rest);
    }
  }
  return on_plan;
}

// Swing foot (x, y, yaw) at `elapsed` seconds into a swing of `duration`, from rest at
// `from` toward `target`: the quintic of SwingAxis::advance() from rest.
FootPose swing_from_rest(const FootPose& from, double tx, double ty, double tyaw, double duration, double elapsed) {
  SwingAxis x{from.x, 0.0, 0.0}, y{from.y, 0.0, 0.0}, yaw{from.yaw, 0.0, 0.0};
  FootPose p;
  if (elapsed > 0.0) {
    x.advance(tx, duration, elapsed);
    y.advance(ty, duration, elapsed);
    yaw.advance(tyaw, duration, elapsed);
  }
  p.x = x.p;
  p.y = y.p;
  p.yaw = yaw.p;
  return p;
}

}  // namespace

Status predict(const WpgModel& m, const WpgData& d, double t_ahead, WpgSample& out) {
  if (!m.valid || !d.initialized) return Status::not_ready;
  if (!std::isfinite(t_ahead) || t_ahead < 0.0) return Status::invalid_argument;
  const WpgConfig& c = m.config;
  out = WpgSample{};
  out.t_ahead = t_ahead;

  // ---- CoM and reference ZMP -----------------------------------------------------------
  double cx[3], cy[3];
  out.beyond_plan = !predict_com(m, d, t_ahead, cx, cy);
  out.com_pos[0] = cx[0];
  out.com_pos[1] = cy[0];
  out.com_pos[2] = c.com_height;
  out.com_vel[0] = cx[1];
  out.com_vel[1] = cy[1];
  out.com_acc[0] = cx[2];
  out.com_acc[1] = cy[2];
  const double hg = c.com_height / c.gravity;
  out.zmp[0] = cx[0] - hg * cx[2];
  out.zmp[1] = cy[0] - hg * cy[2];

  // ---- feet and gait schedule ----------------------------------------------------------
  FootPose feet[2] = {d.feet[0], d.feet[1]};  // a copy, indexed by index(Foot)
  out.gait = d.gait;
  out.phase = SupportPhase::double_support;
  if (d.gait == GaitState::walking) {
    const double ss = c.single_support;
    const double tau = d.tau + t_ahead;  // [s] after the start of the current step
    Foot support = d.support;
    double lift = d.ds_current, land = d.ds_current + ss;  // of step i, relative to the current step
    int step = d.step;
    // Step i = 0 is the current one; step i lands on target i (i < kPreviewSteps); the swing
    // of step kPreviewSteps has no previewed target.
    for (int i = 0;; ++i) {
      if (tau < land - kTimeEps || i == kPreviewSteps) {
        if (tau < lift - kTimeEps) break;  // double support of step i
        out.phase = support == Foot::left ? SupportPhase::left_support : SupportPhase::right_support;
        if (i == kPreviewSteps) {
          out.beyond_footsteps = true;  // swing toward an unplanned landing: the foot is held
          break;
        }
        FootPose& f = feet[index(other(support))];
        const double since_lift = tau - lift > 0.0 ? tau - lift : 0.0;
        if (i == 0 && d.tau > lift + kTimeEps) {
          // Current swing in flight: its quintic from the present state (SwingAxis).
          SwingAxis x = d.swing_x, y = d.swing_y, yaw = d.swing_yaw;
          const double remaining = land - d.tau;
          x.advance(d.target_x[0], remaining, t_ahead);
          y.advance(d.target_y[0], remaining, t_ahead);
          yaw.advance(d.target_yaw[0], remaining, t_ahead);
          f.x = x.p;
          f.y = y.p;
          f.yaw = yaw.p;
        } else {
          f = swing_from_rest(f, d.target_x[i], d.target_y[i], d.target_yaw[i], ss, since_lift);
        }
        f.z = swing_height(since_lift / ss, c.step_height);
        break;
      }
      // Touch-down of step i on landing target i, at rest.
      const Foot swing = other(support);
      FootPose& f = feet[index(swing)];
      f.x = d.target_x[i];
      f.y = d.target_y[i];
      f.z = 0.0;
      f.yaw = d.target_yaw[i];
      ++step;
      support = swing;
      if (d.closing_step >= 0 && step >= d.closing_step) {
        out.gait = GaitState::standing;  // the closing step ends the walk
        break;
      }
      lift = land + c.double_support;
      land = lift + ss;
    }
  }
  out.left = feet[index(Foot::left)];
  out.right = feet[index(Foot::right)];

  // ---- trunk yaw -------------------------------------------------------------------------
  double yaw = d.trunk_yaw;
  if (d.gait == GaitState::walking) yaw += d.ref_omega * d.velocity_scale * t_ahead;
  const double yl = feet[index(Foot::left)].yaw, yr = feet[index(Foot::right)].yaw;
  const double lo = (yl > yr ? yl : yr) - c.hip_yaw_limit;
  const double hi = (yl < yr ? yl : yr) + c.hip_yaw_limit;
  if (lo <= hi) yaw = yaw < lo ? lo : (yaw > hi ? hi : yaw);
  out.trunk_yaw = yaw;
  return Status::ok;
}

}  // namespace walkreach::wpg
