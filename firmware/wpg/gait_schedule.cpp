// Gait schedule of the walking pattern generator (docs/wpg.md "Gait", "Stop", "Swing foot"):
// which foot supports the ZMP at each time of the horizon, the previewed footstep yaw, and
// the step cycle advanced every tick. Equation numbers refer to Herdt et al. 2010.
#include <cmath>

#include "firmware/wpg/wpg_internal.hpp"

namespace walkreach::wpg::internal {

double next_step_start(const WpgModel& m, const WpgData& d) {
  return d.ds_current + m.config.single_support - d.tau;
}

int closing_offset(const WpgData& d) { return d.closing_step >= 0 ? d.closing_step - d.step : 1000; }

void support_at(const WpgModel& m, const WpgData& d, double t, bool first_tick, Support& s) {
  const WpgConfig& c = m.config;
  s = Support{};
  s.hx = half_length(m);
  s.hy = half_width(m);
  if (d.gait == GaitState::standing) {
    s.known = true;
    s.polygon = d.double_support_hull;
    s.step = d.step;
    s.moving = false;
    return;
  }
  const double st1 = next_step_start(m, d);
  int i = 0;
  if (t >= st1 - kTimeEps) i = 1 + static_cast<int>(std::floor((t - st1 + kTimeEps) / m.step_period));
  if (i > kPreviewSteps) i = kPreviewSteps;
  s.step = d.step + i;
  const int ic = closing_offset(d);
  if (i >= ic) {
    // Standing after the closing step: hull of the two aligned feet, a rectangle attached
    // to the foot before the closing one.
    const int base = ic - 1;
    const double yaw = d.foot_yaw[base];
    const double half = 0.5 * c.feet_distance * side_of(d.foot_of[ic]);
    s.known = false;
    if (base >= 1) s.wf[base - 1] = 1.0;
    const double bx = base >= 1 ? 0.0 : d.feet[index(d.support)].x;
    const double by = base >= 1 ? 0.0 : d.feet[index(d.support)].y;
    s.ox = bx - std::sin(yaw) * half;
    s.oy = by + std::cos(yaw) * half;
    s.yaw = yaw;
    s.hy = half_width(m) + 0.5 * c.feet_distance;
    s.moving = false;
    if (base < 1) {
      s.known = true;
      s.polygon = rectangle_polygon(s.ox, s.oy, yaw, s.hx, s.hy);
    }
    return;
  }
  if (i == 0) {
    const FootPose& sp = d.feet[index(d.support)];
    if (t + d.tau < d.ds_current - kTimeEps) {
      s.known = true;
      s.polygon = d.double_support_hull;
    } else {
      s.known = true;
      s.polygon = rectangle_polygon(sp.x, sp.y, sp.yaw, s.hx, s.hy);
    }
    return;
  }
  if (first_tick && i == 1 && d.target_frozen && t - st1 < c.double_support) {
    const FootPose& sp = d.feet[index(d.support)];
    s.known = true;
    s.polygon = two_feet_hull(sp.x, sp.y, sp.yaw, d.target_x[0], d.target_y[0], d.target_yaw[0], s.hx, s.hy);
    return;
  }
  // Single support on previewed footstep i: its rectangle. Double support at the start of
  // step i (fraction sigma in [0, 1]): the foot rectangle sliding from the previous
  // support foot to footstep i, centre (1 - sigma) F_{i-1} + sigma F_i, linear in the
  // footsteps and inside the two-feet hull (a Minkowski combination of the two soles).
  const double since = t - (st1 + (i - 1) * m.step_period);
  const double sigma = since < c.double_support ? clampd(since / c.double_support, 0.0, 1.0) : 1.0;
  s.known = false;
  s.wf[i - 1] = sigma;
  if (i == 1) {
    const FootPose& sp = d.feet[index(d.support)];
    s.ox = (1.0 - sigma) * sp.x;
    s.oy = (1.0 - sigma) * sp.y;
  } else {
    s.wf[i - 2] = 1.0 - sigma;
  }
  s.yaw = (1.0 - sigma) * d.foot_yaw[i - 1] + sigma * d.foot_yaw[i];
}

// Whether the velocity reference applies at time t from now (walking, before the
// closing step).
bool moving_at(const WpgModel& m, const WpgData& d, double t) {
  if (d.gait != GaitState::walking) return false;
  if (d.closing_step < 0) return true;
  const int ic = d.closing_step - d.step;
  const double start = next_step_start(m, d) + (ic - 1) * m.step_period;
  return t < start;
}

// Herdt Sec. IV: orientation from the yaw-rate reference, outside the QP, with the
// inter-foot yaw limit.
void preview_feet(const WpgModel& m, WpgData& d, double omega) {
  const WpgConfig& c = m.config;
  d.foot_of[0] = d.support;
  d.foot_of[1] = other(d.support);
  d.foot_of[2] = d.support;
  d.foot_yaw[0] = d.feet[index(d.support)].yaw;
  const double st1 = next_step_start(m, d);
  for (int i = 1; i <= kPreviewSteps; ++i) {
    const double t_mid = st1 + (i - 1) * m.step_period + c.double_support + 0.5 * c.single_support;
    const double wanted = d.trunk_yaw + omega * t_mid;
    d.foot_yaw[i] = clampd(wanted, d.foot_yaw[i - 1] - c.max_interfoot_yaw, d.foot_yaw[i - 1] + c.max_interfoot_yaw);
  }
  if (d.target_frozen) d.foot_yaw[1] = d.target_yaw[0];
  const int ic = closing_offset(d);
  for (int i = 1; i <= kPreviewSteps; ++i) {
    if (i >= ic) d.foot_yaw[i] = d.foot_yaw[ic - 1];
  }
}

// For a trunk-frame velocity (vx, vy) the mean displacement per step is v P, and the
// lateral distances alternate around a width that keeps both inside the reachable region.
void nominal_step(const WpgModel& m, Foot f, double vx, double vy, double& lx, double& ly) {
  const WpgConfig& c = m.config;
  const double P = m.step_period;
  lx = clampd(vx * P, c.step_x_min, c.step_x_max);
  const double lateral = std::fabs(vy) * P;
  double base = c.feet_distance;
  if (base < c.step_y_min + lateral) base = c.step_y_min + lateral;
  const double side = side_of(f);
  const double toward = side * vy >= 0.0 ? 1.0 : -1.0;  // stepping toward the motion
  ly = side * clampd(base + toward * lateral, c.step_y_min, c.step_y_max);
}

void world_velocity(double yaw, double vx, double vy, double& wx, double& wy) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  wx = c * vx - s * vy;
  wy = s * vx + c * vy;
}

void update_hull(const WpgModel& m, WpgData& d) {
  const FootPose& l = d.feet[index(Foot::left)];
  const FootPose& r = d.feet[index(Foot::right)];
  d.double_support_hull = two_feet_hull(l.x, l.y, l.yaw, r.x, r.y, r.yaw, half_length(m), half_width(m));
}

void begin_step(const WpgModel& m, WpgData& d) {
  const Foot swing = other(d.support);
  const FootPose& f = d.feet[index(swing)];
  d.swing_x = SwingAxis{f.x, 0.0, 0.0};
  d.swing_y = SwingAxis{f.y, 0.0, 0.0};
  d.swing_yaw = SwingAxis{f.yaw, 0.0, 0.0};
  d.swing_z = 0.0;
  d.target_frozen = false;
  update_hull(m, d);
}

void apply_gait_requests(const WpgModel& m, WpgData& d, double vy, double omega) {
  if (d.gait == GaitState::standing && d.start_request) {
    d.gait = GaitState::walking;
    // The first swing foot is the one on the side of the lateral / turning motion.
    const bool left_first = d.start_swing_given ? d.start_swing == Foot::left : vy > 0.0 || (vy == 0.0 && omega > 0.0);
    d.support = left_first ? Foot::right : Foot::left;
    d.tau = 0.0;
    d.ds_current = m.config.start_double_support;  // start in double support (docs/wpg.md "Gait")
    d.closing_step = -1;
    begin_step(m, d);
  }
  d.start_request = false;
  if (d.stop_request >= 0) {
    // A landing point already frozen stays: the closing step is then the one after.
    if (d.gait == GaitState::walking) {
      d.closing_step = d.step + 1 + d.stop_request + (d.target_frozen ? 1 : 0);
      d.closing_from_plan = false;
    }
    d.stop_request = -1;
  }
  if (d.fixed_close_pending && d.gait == GaitState::walking) {
    // The plan's last footstep closes the walk, unless its landing is frozen or past.
    const int last = d.fixed.steps[d.fixed.count - 1].step;
    const int earliest = d.step + 1 + (d.target_frozen ? 1 : 0);
    d.closing_step = last >= earliest ? last : earliest;
    d.closing_from_plan = true;
    d.fixed_close_pending = false;
  }
}

bool fixed_footstep(const WpgData& d, int step, Foot foot, double& x, double& y) {
  for (int i = 0; i < d.fixed.count; ++i) {
    const FixedFootstep& f = d.fixed.steps[i];
    if (f.step != step) continue;
    if (f.foot != foot) return false;
    x = f.x, y = f.y;
    return true;
  }
  return false;
}

double clamp_to_reachable(const WpgModel& m, double px, double py, double yaw, Foot foot, double& x, double& y) {
  const WpgConfig& c = m.config;
  const double ca = std::cos(yaw), sa = std::sin(yaw), side = side_of(foot);
  const double dx = x - px, dy = y - py;
  const double ahead = ca * dx + sa * dy, lateral = side * (-sa * dx + ca * dy);
  const double a = clampd(ahead, c.step_x_min, c.step_x_max), l = clampd(lateral, c.step_y_min, c.step_y_max);
  x = px + ca * a - sa * side * l;
  y = py + sa * a + ca * side * l;
  return std::sqrt((a - ahead) * (a - ahead) + (l - lateral) * (l - lateral));
}

void advance_step_cycle(const WpgModel& m, WpgData& d) {
  if (d.gait != GaitState::walking) return;
  const WpgConfig& c = m.config;
  const double dt = c.control_period;
  const double tau0 = d.tau, tau1 = d.tau + dt;
  const double lift = d.ds_current, land = d.ds_current + c.single_support;
  const Foot swing = other(d.support);
  if (tau1 > lift + kTimeEps) {
    const double from = tau0 > lift ? tau0 : lift;
    const double remaining = land - from;
    const double step_dt = (tau1 < land ? tau1 : land) - from;
    d.swing_x.advance(d.target_x[0], remaining, step_dt);
    d.swing_y.advance(d.target_y[0], remaining, step_dt);
    d.swing_yaw.advance(d.target_yaw[0], remaining, step_dt);
    d.swing_z = swing_height((tau1 - lift) / c.single_support, c.step_height);
    if (land - tau1 <= c.footstep_freeze_time + kTimeEps) d.target_frozen = true;
  }
  d.tau = tau1;
  if (tau1 >= land - kTimeEps) {
    // Touch-down: the swing foot is at its landing point, at rest.
    FootPose& f = d.feet[index(swing)];
    f.x = d.target_x[0];
    f.y = d.target_y[0];
    f.z = 0.0;
    f.yaw = d.target_yaw[0];
    ++d.step;
    d.support = swing;
    // What is left of this tick after the landing; below the schedule's tolerance it is the
    // rounding of the summed ticks, and the next step starts at exactly 0, so that every step
    // repeats the phases of the last one bit for bit (the Hessian cache's key, docs/wpg.md
    // "1.1 Incremental build"; the residual would otherwise grow by 6.7e-16 s per step).
    d.tau = tau1 - land;
    if (d.tau < kTimeEps) d.tau = 0.0;
    d.ds_current = c.double_support;
    for (int i = 0; i + 1 < kPreviewSteps; ++i) {
      d.target_x[i] = d.target_x[i + 1];
      d.target_y[i] = d.target_y[i + 1];
      d.target_yaw[i] = d.target_yaw[i + 1];
    }
    begin_step(m, d);
    if (d.closing_step >= 0 && d.step >= d.closing_step) {
      d.gait = GaitState::standing;
      d.closing_step = -1;
      d.plan_valid = false;  // the plan's footsteps refer to the walking schedule
    }
  }
}

}  // namespace walkreach::wpg::internal

namespace walkreach::wpg {

ConvexPolygon current_support_polygon(const WpgModel& m, const WpgData& d) {
  const bool single = d.gait == GaitState::walking && d.tau >= d.ds_current - internal::kTimeEps;
  if (!single) return d.double_support_hull;
  const FootPose& s = d.feet[index(d.support)];
  return rectangle_polygon(s.x, s.y, s.yaw, internal::half_length(m), internal::half_width(m));
}

}  // namespace walkreach::wpg
