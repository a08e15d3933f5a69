// Walking pattern generator: configuration, init and the tick (see wpg.hpp and
// docs/wpg.md; the gait schedule is in gait_schedule.cpp, the QP in wpg_qp.cpp).
// Equation numbers refer to Herdt et al. 2010 (Advanced Robotics 24).
#include "firmware/wpg/wpg.hpp"

#include <cmath>

#include "firmware/wpg/wpg_internal.hpp"

namespace walkreach::wpg {
namespace {

using namespace internal;

bool validate(const WpgConfig& c) {
  const double values[] = {c.sample_period, c.control_period, c.single_support, c.double_support,
                           c.start_double_support, c.com_height, c.gravity, c.alpha, c.beta, c.gamma,
                           c.footstep_regularization, c.foot_length, c.foot_width, c.zmp_margin, c.feet_distance,
                           c.step_x_min, c.step_x_max, c.step_y_min, c.step_y_max, c.max_interfoot_yaw,
                           c.hip_yaw_limit, c.step_height, c.footstep_freeze_time, c.terminal_box, c.velocity_window, c.max_velocity, c.max_yaw_rate, c.max_reference_acceleration, c.max_yaw_acceleration,
                           c.fallback_velocity_scale, c.velocity_scale_recovery};
  for (double v : values) {
    if (!finite(v)) return false;
  }
  if (c.sample_period <= 0.0 || c.control_period <= 0.0 || c.control_period > c.sample_period) return false;
  if (c.single_support < c.sample_period || c.double_support <= 0.0 || c.double_support > c.sample_period) return false;
  if (c.start_double_support < c.double_support) return false;
  // The two-feet hull rows are sized for a start double support of at most N T / 2.
  if (c.start_double_support > 0.5 * kHorizon * c.sample_period + kTimeEps) return false;
  if (!(c.terminal_box > 0.0)) return false;
  if (c.velocity_window < 0.0 || c.velocity_window > kHorizon * c.sample_period + kTimeEps) return false;
  if (c.velocity_window == 0.0 && 2.0 * (c.single_support + c.double_support) > kHorizon * c.sample_period + kTimeEps) {
    return false;
  }
  if (c.control_period * (WpgData::kHistory - 1) < kHorizon * c.sample_period) return false;
  if (c.com_height <= 0.1 || c.com_height > 3.0 || c.gravity <= 0.0) return false;
  if (c.alpha < 0.0 || c.beta < 0.0 || c.gamma <= 0.0 || c.footstep_regularization <= 0.0) return false;
  if (c.foot_length <= 2.0 * c.zmp_margin || c.foot_width <= 2.0 * c.zmp_margin || c.zmp_margin < 0.0) return false;
  if (c.step_x_min >= c.step_x_max || c.step_y_min >= c.step_y_max || c.step_y_min < 0.0) return false;
  if (c.feet_distance < c.step_y_min || c.feet_distance > c.step_y_max) return false;
  if (c.max_interfoot_yaw <= 0.0 || c.hip_yaw_limit <= 0.0 || c.step_height < 0.0) return false;
  if (c.footstep_freeze_time < 0.0 || c.footstep_freeze_time >= c.single_support) return false;
  if (c.max_velocity < 0.0 || c.max_yaw_rate < 0.0) return false;
  if (!(c.max_reference_acceleration > 0.0) || !(c.max_yaw_acceleration > 0.0)) return false;
  if (c.fallback_velocity_scale < 0.0 || c.fallback_velocity_scale > 1.0 || c.velocity_scale_recovery < 0.0) return false;
  if (c.qp_max_iterations < 1 || c.qp_max_iterations > 10000) return false;
  return true;
}

// The references of this tick (trunk frame): finite, clamped, rate-limited (the limited
// values are the state WpgData::ref_*), scaled by the fallback factor.
struct Reference {
  double vx = 0.0, vy = 0.0, omega = 0.0;
};
Reference limited_reference(const WpgModel& m, WpgData& d, const WpgInput& input, WpgStatus& status) {
  const WpgConfig& c = m.config;
  const double dt = c.control_period;
  double vx = input.vx, vy = input.vy, omega = input.omega;
  if (!finite(vx) || !finite(vy) || !finite(omega)) {
    vx = vy = omega = 0.0;
    status = WpgStatus::invalid_input;
  }
  const double speed = std::sqrt(vx * vx + vy * vy);
  if (speed > c.max_velocity) {
    vx *= c.max_velocity / speed;
    vy *= c.max_velocity / speed;
  }
  omega = clampd(omega, -c.max_yaw_rate, c.max_yaw_rate);
  const double dv = c.max_reference_acceleration * dt, dw = c.max_yaw_acceleration * dt;
  d.ref_vx += clampd(vx - d.ref_vx, -dv, dv);
  d.ref_vy += clampd(vy - d.ref_vy, -dv, dv);
  d.ref_omega += clampd(omega - d.ref_omega, -dw, dw);
  return {d.ref_vx * d.velocity_scale, d.ref_vy * d.velocity_scale, d.ref_omega * d.velocity_scale};
}

struct QpResult {
  qp::QpStatus status = qp::QpStatus::not_solved;
  int iterations = 0;
};
// Builds and solves the QP of this tick; on success d.solution holds [X_x; X_y]. A failed
// factorization of the Hessian is the tick's status (nothing is solved).
QpResult solve_qp(const WpgModel& m, WpgData& d, const Reference& ref) {
  const WpgConfig& c = m.config;
  QpResult result;
  result.status = build_qp(m, d, ref.vx, ref.vy, ref.omega);
  if (result.status != qp::QpStatus::ok) return result;
  fill_least_distance(d);
  warm_start(d);
  // Warm start from the previous active set; in the rare case it cycles (degenerate,
  // ill-conditioned rows: 1 tick in 240,000 of random walking), the same QP is solved
  // again from an empty active set. Both attempts are bounded.
  d.solver.settings().max_iterations = c.qp_max_iterations / 2 > 0 ? c.qp_max_iterations / 2 : 1;
  result.status = d.solver.solve_least_distance(true);
  result.iterations = d.solver.iterations();
  if (result.status == qp::QpStatus::iteration_limit || result.status == qp::QpStatus::ill_conditioned) {
    d.solver.settings().max_iterations = c.qp_max_iterations;
    result.status = d.solver.solve_least_distance(false);
    result.iterations += d.solver.iterations();
  }
  if (result.status == qp::QpStatus::ok) {
    constexpr int n = kAxisVariables;
    Eigen::Matrix<double, n, 1> x = d.solver.u().head<n>(), y = d.solver.u().segment<n>(n);
    qp::back_substitute_transposed(d.L, n, x);
    qp::back_substitute_transposed(d.L, n, y);
    d.solution.head<n>() = x;
    d.solution.segment<n>(n) = y;
  }
  return result;
}

struct Jerk {
  double x = 0.0, y = 0.0;
};
// A solved QP becomes the plan: its first jerks, its footsteps, its active set for the
// next warm start.
Jerk accept_solution(const WpgModel& m, WpgData& d) {
  constexpr int n = kAxisVariables;
  remember_active_set(d);
  d.plan = d.solution;
  d.plan_age = 0.0;
  d.plan_valid = true;
  d.velocity_scale = clampd(d.velocity_scale + m.config.velocity_scale_recovery, 0.0, 1.0);
  if (d.gait == GaitState::walking) {
    for (int i = 0; i < kPreviewSteps; ++i) {
      if (i == 0 && d.target_frozen) continue;
      d.target_x[i] = d.solution(kJerks + i);
      d.target_y[i] = d.solution(n + kJerks + i);
      d.target_yaw[i] = d.foot_yaw[i + 1];
    }
  }
  return {d.solution(0), d.solution(n)};
}

// Safe fallback: keep the last feasible plan (its jerk at the plan's age), reduce the
// velocity reference; never NaN.
Jerk fall_back(const WpgModel& m, WpgData& d, WpgStatus& status) {
  const WpgConfig& c = m.config;
  constexpr int n = kAxisVariables;
  d.active_tag_count = 0;
  d.velocity_scale *= c.fallback_velocity_scale;
  // Jerk interval of the plan at its age: [0, dt) -> 0, [dt, T) -> 1, [kT, (k+1)T) -> k + 1.
  const int k = d.plan_age < c.control_period - kTimeEps
                    ? 0
                    : (d.plan_age < c.sample_period - kTimeEps
                           ? 1
                           : 1 + static_cast<int>(std::floor(d.plan_age / c.sample_period + 1e-9)));
  if (d.plan_valid && k < kJerks) {
    status = WpgStatus::qp_fallback;
    return {d.plan(k), d.plan(n + k)};
  }
  // Plan exhausted: bring the CoM acceleration to zero over one sample period.
  status = WpgStatus::fallback_exhausted;
  return {-d.cx(2) / c.sample_period, -d.cy(2) / c.sample_period};
}

// CoM: exact integration over one tick, recorded in the history ring buffer.
void advance_com(const WpgModel& m, WpgData& d, const Jerk& jerk) {
  d.cx = m.A_tick * d.cx + m.B_tick * jerk.x;
  d.cy = m.A_tick * d.cy + m.B_tick * jerk.y;
  d.time += m.config.control_period;
  d.history_head = (d.history_head + 1) % WpgData::kHistory;
  d.history_x[d.history_head] = d.cx(0);
  d.history_y[d.history_head] = d.cy(0);
}

// Trunk yaw within the hip-yaw range of both feet.
void limit_trunk_yaw(const WpgModel& m, WpgData& d) {
  const double limit = m.config.hip_yaw_limit;
  const double yl = d.feet[index(Foot::left)].yaw, yr = d.feet[index(Foot::right)].yaw;
  const double lo = (yl > yr ? yl : yr) - limit;
  const double hi = (yl < yr ? yl : yr) + limit;
  if (lo <= hi) d.trunk_yaw = clampd(d.trunk_yaw, lo, hi);
}

void write_output(const WpgModel& m, const WpgData& d, const QpResult& qp, WpgOutput& out) {
  const WpgConfig& c = m.config;
  out.time = d.time;
  out.com_pos[0] = d.cx(0);
  out.com_pos[1] = d.cy(0);
  out.com_pos[2] = c.com_height;
  out.com_vel[0] = d.cx(1);
  out.com_vel[1] = d.cy(1);
  out.com_vel[2] = 0.0;
  out.com_acc[0] = d.cx(2);
  out.com_acc[1] = d.cy(2);
  out.com_acc[2] = 0.0;
  out.zmp[0] = lipm_zmp(d.cx, c.com_height, c.gravity);
  out.zmp[1] = lipm_zmp(d.cy, c.com_height, c.gravity);
  const bool single = d.gait == GaitState::walking && d.tau >= d.ds_current - kTimeEps;
  const Foot swing = other(d.support);
  FootPose feet[2] = {d.feet[0], d.feet[1]};  // a copy, indexed by index(Foot)
  if (single) {
    FootPose& f = feet[index(swing)];
    f.x = d.swing_x.p;
    f.y = d.swing_y.p;
    f.z = d.swing_z;
    f.yaw = d.swing_yaw.p;
  }
  out.left = feet[index(Foot::left)];
  out.right = feet[index(Foot::right)];
  out.phase = !single ? SupportPhase::double_support
                      : (d.support == Foot::left ? SupportPhase::left_support : SupportPhase::right_support);
  out.gait = d.gait;
  out.step_index = d.step;
  out.trunk_yaw = d.trunk_yaw;
  for (int i = 0; i < kPreviewSteps; ++i) {
    out.planned[i].x = d.target_x[i];
    out.planned[i].y = d.target_y[i];
    out.planned[i].z = 0.0;
    out.planned[i].yaw = d.target_yaw[i];
  }
  out.qp_status = qp.status;
  out.qp_iterations = qp.iterations;
  out.velocity_scale = d.velocity_scale;
  out.fixed_footsteps = (d.fixed_mask & 1u ? 1 : 0) + (d.fixed_mask & 2u ? 1 : 0);
  out.fixed_clamp = d.fixed_clamp;
}

}  // namespace

Status check_config(const WpgConfig& config) { return validate(config) ? Status::ok : Status::invalid_argument; }

Status init_model(const WpgConfig& config, WpgModel& model) {
  model.valid = false;
  if (!validate(config)) return Status::invalid_argument;
  model.config = config;
  const WpgConfig& c = config;
  const double dt = c.control_period;
  double durations[kJerks];
  durations[0] = dt;
  durations[1] = c.sample_period - dt;
  for (int k = 2; k < kJerks; ++k) durations[k] = c.sample_period;
  model.lipm.build(durations, c.com_height, c.gravity);
  const auto& P = model.lipm;
  // Windowed velocity: sample k (time kT) minus the position at kT - W; rows of the samples
  // (index k in the lipm matrices), 0 = now (state only), negative = past (history).
  const double window = c.velocity_window > 0.0 ? c.velocity_window : 2.0 * (c.single_support + c.double_support);
  model.window_samples = static_cast<int>(std::lround(window / c.sample_period));
  model.window = model.window_samples * c.sample_period;
  const int Wk = model.window_samples;
  model.Av.setZero();
  model.Avs.setZero();
  for (int k = 1; k <= kHorizon; ++k) {
    model.Av.row(k - 1) = P.Ppu.row(k);
    model.Avs.row(k - 1) = P.Pps.row(k);
    const int back = k - Wk;
    if (back >= 1) {
      model.Av.row(k - 1) -= P.Ppu.row(back);
      model.Avs.row(k - 1) -= P.Pps.row(back);
    } else if (back == 0) {
      model.Avs(k - 1, 0) -= 1.0;
    }
  }
  const auto Sz = P.Pzu.bottomRows<kHorizon>();
  Eigen::Matrix<double, kJerks, kJerks> jerk_weight = Eigen::Matrix<double, kJerks, kJerks>::Zero();
  for (int k = 0; k < kJerks; ++k) jerk_weight(k, k) = durations[k] / c.sample_period;  // int jerk^2 dt / T
  const double W = model.window;
  model.Qjj = c.alpha / (W * W) * model.Av.transpose().lazyProduct(model.Av) + c.beta * Sz.transpose().lazyProduct(Sz) +
              c.gamma * jerk_weight;
  model.aAvT = c.alpha / W * model.Av.transpose();
  model.bPzuT = c.beta * Sz.transpose();
  model.Gs = c.alpha / (W * W) * model.Av.transpose().lazyProduct(model.Avs) +
             c.beta * Sz.transpose().lazyProduct(P.Pzs.bottomRows<kHorizon>());
  model.A_tick = lipm_a(dt);
  model.B_tick = lipm_b(dt);
  model.step_period = c.single_support + c.double_support;
  model.valid = true;
  return Status::ok;
}

Status init(const WpgModel& model, WpgData& data, const FootPose& left, const FootPose& right) {
  data.initialized = false;
  if (!model.valid) return Status::not_ready;
  if (!finite(left.x) || !finite(left.y) || !finite(left.yaw) || !finite(right.x) || !finite(right.y) ||
      !finite(right.yaw)) {
    return Status::invalid_argument;
  }
  data.feet[index(Foot::left)] = left;
  data.feet[index(Foot::right)] = right;
  data.feet[index(Foot::left)].z = data.feet[index(Foot::right)].z = 0.0;
  data.cx = Vec3(0.5 * (left.x + right.x), 0.0, 0.0);
  data.cy = Vec3(0.5 * (left.y + right.y), 0.0, 0.0);
  data.time = 0.0;
  data.gait = GaitState::standing;
  data.step = 0;
  data.tau = 0.0;
  data.ds_current = model.config.double_support;
  data.support = Foot::left;
  data.closing_step = -1;
  data.stop_request = -1;
  data.start_request = false;
  data.start_swing_given = false;
  data.closing_from_plan = false;
  clear_footstep_plan(data);
  data.fixed_mask = 0;
  data.fixed_clamp = 0.0;
  data.trunk_yaw = 0.5 * (left.yaw + right.yaw);
  data.velocity_scale = 1.0;
  data.ref_vx = data.ref_vy = data.ref_omega = 0.0;
  for (int i = 0; i < kPreviewSteps; ++i) {
    data.target_x[i] = data.cx(0);
    data.target_y[i] = data.cy(0);
    data.target_yaw[i] = data.trunk_yaw;
  }
  data.target_frozen = false;
  update_hull(model, data);
  for (int i = 0; i < WpgData::kHistory; ++i) {
    data.history_x[i] = data.cx(0);
    data.history_y[i] = data.cy(0);
    data.ref_history_x[i] = data.ref_history_y[i] = 0.0;
  }
  data.history_head = 0;
  data.solver.settings().max_iterations = model.config.qp_max_iterations;
  data.solver.clear_active_set();
  data.active_tag_count = 0;
  data.solution.setZero();
  data.plan.setZero();
  data.plan_valid = false;
  data.plan_age = 1e9;
  data.last_qp_status = qp::QpStatus::not_solved;
  // The cached factors belong to the model of this init; the enabled switch is kept.
  for (HessianPhase& p : data.hessian_cache.phases) p.used = false;
  for (HessianJerkBlock& b : data.hessian_cache.jerk_blocks) b.used = false;
  data.hessian_cache.next_jerk_block = 0;
  data.hessian_cache.hits = data.hessian_cache.misses = 0;
  data.initialized = true;
  return Status::ok;
}

Status init(const WpgModel& model, WpgData& data) {
  FootPose l, r;
  l.y = 0.5 * model.config.feet_distance;
  r.y = -0.5 * model.config.feet_distance;
  return init(model, data, l, r);
}

namespace {
// A closing step that an earlier plan's close_on_last set is withdrawn with that plan,
// unless its landing is already frozen (then the walk stops there).
void cancel_plan_closing(WpgData& data) {
  if (!data.closing_from_plan) return;
  data.closing_from_plan = false;
  if (data.closing_step >= data.step + 1 + (data.target_frozen ? 1 : 0)) data.closing_step = -1;
}
}  // namespace

void request_start(WpgData& data) {
  data.start_request = true;
  data.start_swing_given = false;
}

void request_start(WpgData& data, Foot first_swing) {
  data.start_request = true;
  data.start_swing_given = true;
  data.start_swing = first_swing;
}

Status set_footstep_plan(WpgData& data, const FootstepPlan& plan) {
  if (plan.count < 0 || plan.count > kMaxFixedFootsteps) return Status::invalid_argument;
  for (int i = 0; i < plan.count; ++i) {
    const FixedFootstep& f = plan.steps[i];
    if (!finite(f.x) || !finite(f.y) || f.step < 0) return Status::invalid_argument;
    if (i > 0 && (f.step != plan.steps[i - 1].step + 1 || f.foot == plan.steps[i - 1].foot)) {
      return Status::invalid_argument;
    }
  }
  data.fixed.count = plan.count;
  for (int i = 0; i < plan.count; ++i) data.fixed.steps[i] = plan.steps[i];
  data.fixed.close_on_last = plan.close_on_last;
  data.fixed_close_pending = plan.close_on_last && plan.count > 0;
  if (!data.fixed_close_pending) cancel_plan_closing(data);
  return Status::ok;
}

void clear_footstep_plan(WpgData& data) {
  data.fixed.count = 0;
  data.fixed.close_on_last = false;
  data.fixed_close_pending = false;
  cancel_plan_closing(data);
}

void request_stop(WpgData& data, int more_steps) { data.stop_request = more_steps < 0 ? 0 : more_steps; }

WpgStatus tick(const WpgModel& m, WpgData& d, const WpgInput& input, WpgOutput& out) {
  if (!m.valid || !d.initialized) return WpgStatus::not_initialized;
  WpgStatus status = WpgStatus::ok;
  const Reference ref = limited_reference(m, d, input, status);
  apply_gait_requests(m, d, ref.vy, ref.omega);
  const QpResult qp = solve_qp(m, d, ref);
  d.last_qp_status = qp.status;
  const bool solved = qp.status == qp::QpStatus::ok && d.solution.allFinite();
  const Jerk jerk = solved ? accept_solution(m, d) : fall_back(m, d, status);
  d.plan_age += m.config.control_period;
  advance_com(m, d, jerk);
  if (d.gait == GaitState::walking) d.trunk_yaw += ref.omega * m.config.control_period;
  advance_step_cycle(m, d);
  limit_trunk_yaw(m, d);
  write_output(m, d, qp, out);
  return status;
}

}  // namespace walkreach::wpg
