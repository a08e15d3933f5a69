// Dynamic filter: see dynamic_filter.hpp and docs/filter.md.
#include "firmware/filter/dynamic_filter.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "firmware/model/kinematics.hpp"
#include "firmware/model/zmp.hpp"

namespace walkreach::filter {
namespace {

bool finite(double v) { return std::isfinite(v); }

// Severity of a tick's outcome (dynamic_filter.hpp: most severe first).
int severity(FilterStatus s) {
  switch (s) {
    case FilterStatus::invalid_input: return 4;
    case FilterStatus::no_support: return 3;
    case FilterStatus::ik_inexact: return 2;
    case FilterStatus::correction_limited: return 1;
    default: return 0;
  }
}
FilterStatus worse(FilterStatus a, FilterStatus b) { return severity(b) > severity(a) ? b : a; }

// Severity of an IK outcome, in the order of ik.hpp.
int severity(ik::IkStatus s) {
  switch (s) {
    case ik::IkStatus::invalid_model: return 7;
    case ik::IkStatus::invalid_input: return 6;
    case ik::IkStatus::leg_out_of_reach: return 5;
    case ik::IkStatus::joint_limit_clamped: return 4;
    case ik::IkStatus::velocity_limited: return 3;
    case ik::IkStatus::com_not_converged: return 2;
    case ik::IkStatus::hand_not_converged: return 1;
    case ik::IkStatus::ok: return 0;
  }
  return 7;
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

Eigen::Matrix3d rot_z(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

bool finite_sample(const wpg::WpgSample& s) {
  const double v[] = {s.com_pos[0], s.com_pos[1], s.com_acc[0], s.com_acc[1], s.zmp[0], s.zmp[1],
                      s.left.x, s.left.y, s.left.z, s.left.yaw, s.right.x, s.right.y, s.right.z, s.right.yaw,
                      s.trunk_yaw};
  for (double x : v) {
    if (!finite(x)) return false;
  }
  return true;
}

bool finite_upper(const UpperBodyTargets& u, int n_joints) {
  for (int j = 0; j < n_joints; ++j) {
    if (!finite(u.posture[j])) return false;
  }
  if (!finite(u.waist_z) || !u.waist_tilt.allFinite()) return false;
  if (u.left_hand_active && !u.left_hand.allFinite()) return false;
  if (u.right_hand_active && !u.right_hand.allFinite()) return false;
  if (u.left_hand_active && u.left_hand_pointing && !u.left_hand_axis.allFinite()) return false;
  if (u.right_hand_active && u.right_hand_pointing && !u.right_hand_axis.allFinite()) return false;
  return true;
}

WindowSample& slot(const FilterModel& m, FilterData& d, std::int64_t g) {
  return d.ring[floor_div(g, m.config.sampling_ticks) % kWindowRing];
}

// Upper bound of the grid samples of one window.
int grid_samples(const FilterModel& m) { return m.window_ticks / m.config.sampling_ticks + 2; }

// Result of one window sample: the reference and multibody ZMP of the motion with the
// correction given (nullptr: none) at the ticks `ahead - H`, `ahead`, `ahead + H`.
struct SampleResult {
  FilterStatus status = FilterStatus::ok;
  double zmp_multibody[2] = {};
  double zmp_reference[2] = {};
  double error[2] = {};
};

// Three IK solves at tau - h, tau, tau + h (tau = ahead ticks from now) chained from
// `seed`, central differences, RNEA, multibody ZMP.
SampleResult evaluate(const FilterModel& m, FilterData& d, const FilterInput& in, int ahead,
                      const double (*correction)[kWindowSpan], model::ConfigVector& seed, ik::IkStatus& ik_worst) {
  const FilterConfig& c = m.config;
  const model::Model& model = *m.model;
  const int H = c.fd_ticks;
  SampleResult r;
  for (int s = 0; s < 3; ++s) {
    const int tick_ahead = ahead + (s - 1) * H;
    const double t = tick_ahead * c.control_period;
    if (wpg::predict(*in.wpg_model, *in.wpg_data, t, d.wpg_sample) != Status::ok || !finite_sample(d.wpg_sample)) {
      r.status = FilterStatus::invalid_input;
      return r;
    }
    if (!in.upper.sample(in.upper.context, t, d.upper) || !finite_upper(d.upper, model.n_joints)) {
      r.status = FilterStatus::invalid_input;
      return r;
    }
    if (c.mode == FilterMode::legs) {
      // Upper body frozen at the current tick: its joints, no hand task.
      for (int j = 0; j < model.n_joints; ++j) d.upper.posture[j] = d.current_upper.posture[j];
      d.upper.left_hand_active = d.upper.right_hand_active = false;
      d.upper.left_hand_pointing = d.upper.right_hand_pointing = false;
    }
    const double dx = correction ? correction[0][tick_ahead] : 0.0;
    const double dy = correction ? correction[1][tick_ahead] : 0.0;
    make_targets(d.wpg_sample, d.upper, dx, dy, d.targets);
    const ik::IkStatus st = ik::solve(*m.ik, d.ik_data, d.targets, seed, 0.0, d.q[s]);
    if (severity(st) > severity(ik_worst)) ik_worst = st;
    if (st == ik::IkStatus::invalid_input || st == ik::IkStatus::invalid_model) {
      r.status = FilterStatus::invalid_input;
      return r;
    }
    if (st != ik::IkStatus::ok && st != ik::IkStatus::hand_not_converged) r.status = FilterStatus::ik_inexact;
    seed = d.q[s];
    if (s == 1) {
      r.zmp_reference[0] = d.wpg_sample.zmp[0];
      r.zmp_reference[1] = d.wpg_sample.zmp[1];
    }
  }
  central_differences(model, d.q[0], d.q[1], d.q[2], H * c.control_period, d.v, d.a);
  model::Vector3 zmp;
  const model::ModelStatus zs = model::multibody_zmp(model, d.model_data, d.q[1], d.v, d.a, c.ground_height, zmp);
  if (zs == model::ModelStatus::no_support) {
    r.status = worse(r.status, FilterStatus::no_support);
    r.zmp_multibody[0] = r.zmp_reference[0];  // error taken as zero
    r.zmp_multibody[1] = r.zmp_reference[1];
  } else if (zs != model::ModelStatus::ok || !zmp.allFinite()) {
    r.status = FilterStatus::invalid_input;
    return r;
  } else {
    r.zmp_multibody[0] = zmp.x();
    r.zmp_multibody[1] = zmp.y();
  }
  r.error[0] = r.zmp_reference[0] - r.zmp_multibody[0];
  r.error[1] = r.zmp_reference[1] - r.zmp_multibody[1];
  return r;
}

// Servo reference at ticks n + j, j = 0..span-1, linearly interpolated between grid
// samples and held beyond the last: the window's errors (ring) or, after an iteration, the
// errors linearized about the predicted correction (d.linearized, indexed from g_first).
// Then held for the preview beyond the span (reference[.][span..span+K-1]).
void build_reference(const FilterModel& m, FilterData& d, bool linearized, std::int64_t n, std::int64_t g_first,
                     std::int64_t g_last, int span) {
  const int S = m.config.sampling_ticks;
  const int K = m.window_ticks;
  for (int j = 0; j < span; ++j) {
    const std::int64_t t = n + j;
    std::int64_t ga = floor_div(t, S) * S;
    if (ga > g_last) ga = g_last;
    const std::int64_t gb = ga + S <= g_last ? ga + S : ga;
    const double w = gb > ga ? static_cast<double>(t - ga) / S : 0.0;
    for (int axis = 0; axis < 2; ++axis) {
      double ea, eb;
      if (linearized) {
        ea = d.linearized[axis][(ga - g_first) / S];
        eb = d.linearized[axis][(gb - g_first) / S];
      } else {
        ea = slot(m, d, ga).error[axis];
        eb = slot(m, d, gb).error[axis];
      }
      d.reference[axis][j] = (1.0 - w) * ea + w * eb;
    }
  }
  for (int axis = 0; axis < 2; ++axis) {
    double* r = d.reference[axis];
    for (int j = span; j < span + K; ++j) r[j] = r[span - 1];
  }
}

FilterStatus fail(const FilterModel& m, FilterData& d, FilterOutput& out) {
  reset(m, d);
  const int evaluated = out.samples_evaluated;
  const ik::IkStatus ik_status = out.ik_status;
  out = FilterOutput{};
  out.samples_evaluated = evaluated;
  out.ik_status = ik_status;
  ++d.tick;
  return FilterStatus::invalid_input;
}

}  // namespace

void central_differences(const model::Model& model, const model::ConfigVector& qm, const model::ConfigVector& q0,
                         const model::ConfigVector& qp, double h, model::TangentVector& v, model::TangentVector& a) {
  v.setZero();
  a.setZero();
  // Base orientation: phi_+- = log(R_0' R_+-), body frame (quaternions (x, y, z, w) in q).
  const Eigen::Quaterniond r0(q0[6], q0[3], q0[4], q0[5]);
  const Eigen::Quaterniond rm(qm[6], qm[3], qm[4], qm[5]);
  const Eigen::Quaterniond rp(qp[6], qp[3], qp[4], qp[5]);
  auto log_so3 = [](const Eigen::Quaterniond& rel) {
    Eigen::Vector3d u = rel.vec();
    double w = rel.w();
    if (w < 0.0) {  // the short way round
      u = -u;
      w = -w;
    }
    const double s = u.norm();
    if (s < 1e-12) return Eigen::Vector3d(2.0 * u);  // angle = 2 s to O(s^3)
    return Eigen::Vector3d(2.0 * std::atan2(s, w) / s * u);
  };
  const Eigen::Vector3d phi_p = log_so3(r0.conjugate() * rp);
  const Eigen::Vector3d phi_m = log_so3(r0.conjugate() * rm);
  const Eigen::Vector3d omega = (phi_p - phi_m) / (2.0 * h);
  const Eigen::Vector3d omega_dot = (phi_p + phi_m) / (h * h);
  // Base position: world derivatives, then the base-frame velocity and its derivative.
  const Eigen::Matrix3d R0 = model::base_rotation(q0);
  const Eigen::Vector3d pd = (qp.head<3>() - qm.head<3>()) / (2.0 * h);
  const Eigen::Vector3d pdd = (qp.head<3>() - 2.0 * q0.head<3>() + qm.head<3>()) / (h * h);
  const Eigen::Vector3d v_lin = R0.transpose() * pd;
  v.segment<3>(0) = v_lin;
  v.segment<3>(3) = omega;
  a.segment<3>(0) = R0.transpose() * pdd - omega.cross(v_lin);
  a.segment<3>(3) = omega_dot;
  for (int j = 0; j < model.n_joints; ++j) {
    v[6 + j] = (qp[7 + j] - qm[7 + j]) / (2.0 * h);
    a[6 + j] = (qp[7 + j] - 2.0 * q0[7 + j] + qm[7 + j]) / (h * h);
  }
}

void make_targets(const wpg::WpgSample& w, const UpperBodyTargets& u, double dx, double dy, ik::IkTargets& out) {
  out.left_sole.p = Eigen::Vector3d(w.left.x, w.left.y, w.left.z);
  out.left_sole.R = rot_z(w.left.yaw);
  out.right_sole.p = Eigen::Vector3d(w.right.x, w.right.y, w.right.z);
  out.right_sole.R = rot_z(w.right.yaw);
  out.com_x = w.com_pos[0] + dx;
  out.com_y = w.com_pos[1] + dy;
  out.waist_z = u.waist_z;
  out.waist_R = rot_z(w.trunk_yaw) * u.waist_tilt;
  out.left_hand_active = u.left_hand_active;
  out.right_hand_active = u.right_hand_active;
  out.left_hand = u.left_hand;
  out.right_hand = u.right_hand;
  out.left_hand_pointing = u.left_hand_pointing;
  out.right_hand_pointing = u.right_hand_pointing;
  out.left_hand_axis = u.left_hand_axis;
  out.right_hand_axis = u.right_hand_axis;
  out.posture = u.posture;
}

FilterStatus init_model(const FilterConfig& c, const model::Model& model, const ik::IkModel& ik, FilterModel& out,
                        const PreviewGains* gains) {
  out.valid = false;
  const double values[] = {c.control_period, c.window, c.com_height, c.gravity, c.qe, c.r, c.max_correction,
                           c.ground_height};
  for (double v : values) {
    if (!finite(v)) return FilterStatus::invalid_config;
  }
  if (c.mode != FilterMode::off && c.mode != FilterMode::legs && c.mode != FilterMode::full) {
    return FilterStatus::invalid_config;
  }
  if (!(c.control_period > 0.0 && c.control_period <= 0.1) || !(c.window > 0.0)) return FilterStatus::invalid_config;
  const double ticks = c.window / c.control_period;
  const long K = std::lround(ticks);
  if (K < 1 || K > kMaxWindowTicks || std::fabs(ticks - static_cast<double>(K)) > 1e-6) {
    return FilterStatus::invalid_config;  // the window must be a whole number of ticks within capacity
  }
  if (c.sampling_ticks < 1 || c.sampling_ticks > kMaxSamplingTicks || c.fd_ticks < 1 || c.fd_ticks > kMaxFdTicks ||
      c.iterations < 1 || c.iterations > kMaxIterations || K < c.sampling_ticks + c.fd_ticks || c.fill_per_tick < 0 ||
      c.fill_per_tick > kWindowRing) {
    return FilterStatus::invalid_config;
  }
  if (!(c.com_height > 0.1 && c.com_height < 3.0) || !(c.gravity > 0.0) || !(c.qe > 0.0) || !(c.r > 0.0) ||
      !(c.max_correction > 0.0)) {
    return FilterStatus::invalid_config;
  }
  if (!ik.valid || ik.model != &model) return FilterStatus::invalid_config;
  out.config = c;
  out.model = &model;
  out.ik = &ik;
  out.window_ticks = static_cast<int>(K);
  if (gains) {
    const PreviewConfig& g = gains->config;
    const bool matches = gains->valid && std::fabs(g.dt - c.control_period) <= 1e-12 &&
                         std::fabs(g.com_height - c.com_height) <= 1e-9 && std::fabs(g.gravity - c.gravity) <= 1e-9 &&
                         g.preview_samples >= K;
    if (!matches) return FilterStatus::invalid_config;
    out.gains = *gains;
  } else {
    PreviewConfig pc;
    pc.dt = c.control_period;
    pc.com_height = c.com_height;
    pc.gravity = c.gravity;
    pc.qe = c.qe;
    pc.r = c.r;
    pc.preview_samples = static_cast<int>(K);
    if (compute_preview_gains(pc, out.gains) != PreviewStatus::ok) return FilterStatus::invalid_config;
  }
  // The servo previews exactly the window (gains of a longer table truncated).
  out.gains.config.preview_samples = static_cast<int>(K);
  for (int j = static_cast<int>(K); j < kMaxPreviewSamples; ++j) out.gains.gp[j] = 0.0;
  out.valid = true;
  return FilterStatus::ok;
}

void reset(const FilterModel& m, FilterData& d) {
  for (WindowSample& w : d.ring) w = WindowSample{};
  d.servo[0] = PreviewAxis{};
  d.servo[1] = PreviewAxis{};
  if (m.model) d.q_seed = m.model->half_sitting;
}

FilterStatus init(const FilterModel& m, FilterData& d) {
  d.initialized = false;
  if (!m.valid) return FilterStatus::not_initialized;
  reset(m, d);
  d.tick = 0;
  d.initialized = true;
  return FilterStatus::ok;
}

FilterStatus tick(const FilterModel& m, FilterData& d, const FilterInput& in, FilterOutput& out) {
  out = FilterOutput{};
  if (!m.valid || !d.initialized) return FilterStatus::not_initialized;
  const FilterConfig& c = m.config;
  if (c.mode == FilterMode::off) {
    ++d.tick;
    return FilterStatus::ok;
  }
  if (!in.wpg_model || !in.wpg_data || !in.upper.sample) return fail(m, d, out);
  if (!in.upper.sample(in.upper.context, 0.0, d.current_upper) || !finite_upper(d.current_upper, m.model->n_joints)) {
    return fail(m, d, out);
  }
  const int S = c.sampling_ticks, K = m.window_ticks, H = c.fd_ticks;
  const std::int64_t n = d.tick;
  const std::int64_t g_first = floor_div(n, S) * S;
  const std::int64_t g_last = floor_div(n + K + S - 1, S) * S;  // first grid tick >= n + K
  const int span = static_cast<int>(g_last - n) + H + 1;  // ticks n .. g_last + H
  FilterStatus status = FilterStatus::ok;

  // ---- iteration 0: the WPG's motion, window samples due ------------------------------------
  // Reuse: only samples not yet in the window (normally the one entering at its far end),
  // chained from the far-end seed. Recompute: every sample whose differences lie ahead.
  // With reuse the evaluations of a tick are bounded (1 + fill_per_tick): after init or a
  // reset the window fills from the present outward over several ticks.
  model::ConfigVector& seed = d.q_seed;
  int budget = c.reuse ? 1 + c.fill_per_tick : grid_samples(m);
  for (std::int64_t g = g_first; g <= g_last && budget > 0; g += S) {
    WindowSample& w = slot(m, d, g);
    const int ahead = static_cast<int>(g - n);
    if (ahead < H || (c.reuse && w.tick == g && w.evaluated)) continue;
    --budget;
    const SampleResult r = evaluate(m, d, in, ahead, nullptr, seed, out.ik_status);
    ++out.samples_evaluated;
    if (r.status == FilterStatus::invalid_input) return fail(m, d, out);
    status = worse(status, r.status);
    w.tick = g;
    for (int axis = 0; axis < 2; ++axis) {
      w.error[axis] = r.error[axis];
      w.zmp_multibody[axis] = r.zmp_multibody[axis];
      w.zmp_reference[axis] = r.zmp_reference[axis];
    }
    w.evaluated = true;
  }
  // Samples not evaluated (yet): right after init or reset, those beyond this tick's fill
  // budget and those too close to the present to be differenced from this solution.
  // Their error is taken as zero (the filter warms up from no correction, docs/filter.md
  // "Window").
  for (std::int64_t g = g_first; g <= g_last; g += S) {
    WindowSample& w = slot(m, d, g);
    if (w.tick != g) {
      w = WindowSample{};
      w.tick = g;
    }
  }

  // ---- further Newton-like iterations: the window re-linearized -----------------------------
  // Newton's method on z_multibody(c + dc) = z_ref with the cart-table operator
  // L dc = dc - (z_c/g) ddc as the approximate Jacobian (a chord method): iteration i
  // evaluates the motion with the correction dc_i the servo predicts over the window (run
  // ahead on the current reference, held beyond the window) and replaces the reference by
  // the error linearized there, z_ref - z_multibody(c + dc_i) + L dc_i. If the multibody
  // ZMP responded to the correction exactly as L says, this is the error of iteration 0
  // again: the iterations correct only what the linear model misses (docs/filter.md
  // "Iterations"). One servo: its reference depends on its own prediction only through
  // that second-order remainder.
  build_reference(m, d, false, n, g_first, g_last, span);
  const double hg = c.com_height / c.gravity;
  for (int it = 1; it < c.iterations; ++it) {
    for (int axis = 0; axis < 2; ++axis) {
      PreviewAxis servo = d.servo[axis];
      const double* r = d.reference[axis];
      for (int j = 0; j < span; ++j) {
        d.predicted[axis][j] = servo.x[0];
        d.predicted_zmp[axis][j] = servo.x[0] - hg * servo.x[2];
        preview_step(m.gains, servo, r[j], &r[j + 1]);
      }
    }
    model::ConfigVector& chain = d.q_chain;
    chain = d.q_seed;
    for (std::int64_t g = g_first; g <= g_last; g += S) {
      const int ahead = static_cast<int>(g - n);
      if (ahead < H) continue;
      const SampleResult r = evaluate(m, d, in, ahead, d.predicted, chain, out.ik_status);
      ++out.samples_evaluated;
      if (r.status == FilterStatus::invalid_input) return fail(m, d, out);
      status = worse(status, r.status);
      const int i = static_cast<int>((g - g_first) / S);
      for (int axis = 0; axis < 2; ++axis) d.linearized[axis][i] = r.error[axis] + d.predicted_zmp[axis][ahead];
    }
    // Samples closer than h: their error from the window (iteration 0) as it is.
    for (std::int64_t g = g_first; g <= g_last && static_cast<int>(g - n) < H; g += S) {
      const int i = static_cast<int>((g - g_first) / S);
      for (int axis = 0; axis < 2; ++axis) d.linearized[axis][i] = slot(m, d, g).error[axis];
    }
    build_reference(m, d, true, n, g_first, g_last, span);
  }

  // ---- preview servo: correction of the current sample, one step ----------------------------
  for (int axis = 0; axis < 2; ++axis) {
    PreviewAxis& servo = d.servo[axis];
    double dc = servo.x[0];
    preview_step(m.gains, servo, d.reference[axis][0], &d.reference[axis][1]);
    if (!finite(servo.x[0]) || !finite(servo.x[1]) || !finite(servo.x[2])) return fail(m, d, out);
    if (dc > c.max_correction || dc < -c.max_correction) {
      dc = dc > 0.0 ? c.max_correction : -c.max_correction;
      status = worse(status, FilterStatus::correction_limited);
    }
    out.com_correction[axis] = dc;
  }
  // The current sample (between the grid samples around it).
  {
    const std::int64_t gb = g_first + S <= g_last ? g_first + S : g_first;
    const double w = gb > g_first ? static_cast<double>(n - g_first) / S : 0.0;
    const WindowSample& a = slot(m, d, g_first);
    const WindowSample& b = slot(m, d, gb);
    for (int axis = 0; axis < 2; ++axis) {
      out.zmp_multibody[axis] = (1.0 - w) * a.zmp_multibody[axis] + w * b.zmp_multibody[axis];
      out.zmp_reference[axis] = (1.0 - w) * a.zmp_reference[axis] + w * b.zmp_reference[axis];
      out.zmp_error[axis] = out.zmp_reference[axis] - out.zmp_multibody[axis];
    }
    out.zmp_valid = a.evaluated && b.evaluated;
  }
  ++d.tick;
  return status;
}

}  // namespace walkreach::filter
