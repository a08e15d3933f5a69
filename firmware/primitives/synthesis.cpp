#include "firmware/primitives/synthesis.hpp"

#include <cmath>

namespace walkreach::primitives {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDt = capacity::kControlPeriodUs * 1e-6;  // [s] 5 ms

std::uint32_t ticks_per_action(const PrimitiveModel& m) {
  return static_cast<std::uint32_t>(std::lround(m.period / kDt));
}

// Quintic smoothstep: 0 -> 1 with zero velocity and acceleration at both ends.
double smoothstep5(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// Linear interpolation of a pelvis profile sampled at u = k / (Pp - 1), u in [0, 1].
double profile(const double* p, int size, double u) {
  double x = u * (size - 1);
  if (x <= 0) return p[0];
  if (x >= size - 1) return p[size - 1];
  const int i = static_cast<int>(x);
  const double f = x - i;
  return p[i] + f * (p[i + 1] - p[i]);
}

// Periodic Catmull-Rom interpolation of a guarded phase table at u in [0, P) table units.
// u is wrapped here, not only its integer part: callers can pass exactly P (a tiny
// negative atan2 rounded up to 2 pi, or a zero delay) or slightly below 0.
inline double table_at(const double* t, int size, double u) {
  if (u >= size) u -= size;
  if (u < 0.0) u += size;
  int i = static_cast<int>(u);
  if (i >= size) i = size - 1;  // u rounded up to size after the wrap
  if (i < 0) i = 0;
  double f = u - static_cast<double>(i);
  if (f > 1.0) f = 1.0;
  const double p0 = t[i], p1 = t[i + 1], p2 = t[i + 2], p3 = t[i + 3];
  return p1 + 0.5 * f * (p2 - p0 + f * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + f * (3.0 * (p1 - p2) + p3 - p0)));
}

// Andronov-Hopf oscillators (Sec. 3.3.2), followers coupled to the leader:
//   x' = (1 - r^2) x - omega y + k (x_0 - x),  y' = (1 - r^2) y + omega x + k (y_0 - y).
void hopf(const PrimitiveModel& m, const double* x, const double* y, double* dx, double* dy) {
  for (int j = 0; j < m.sources; ++j) {
    const double r2 = x[j] * x[j] + y[j] * y[j];
    dx[j] = (1.0 - r2) * x[j] - m.omega * y[j];
    dy[j] = (1.0 - r2) * y[j] + m.omega * x[j];
    if (j > 0) {
      dx[j] += m.coupling * (x[0] - x[j]);
      dy[j] += m.coupling * (y[0] - y[j]);
    }
  }
}

void rk4_step(const PrimitiveModel& m, double* x, double* y) {
  constexpr int S = capacity::kMaxSources;
  double k1x[S], k1y[S], k2x[S], k2y[S], k3x[S], k3y[S], k4x[S], k4y[S];
  double tx[S] = {}, ty[S] = {};
  const int n = m.sources;
  hopf(m, x, y, k1x, k1y);
  for (int j = 0; j < n; ++j) tx[j] = x[j] + 0.5 * kDt * k1x[j], ty[j] = y[j] + 0.5 * kDt * k1y[j];
  hopf(m, tx, ty, k2x, k2y);
  for (int j = 0; j < n; ++j) tx[j] = x[j] + 0.5 * kDt * k2x[j], ty[j] = y[j] + 0.5 * kDt * k2y[j];
  hopf(m, tx, ty, k3x, k3y);
  for (int j = 0; j < n; ++j) tx[j] = x[j] + kDt * k3x[j], ty[j] = y[j] + kDt * k3y[j];
  hopf(m, tx, ty, k4x, k4y);
  for (int j = 0; j < n; ++j) {
    x[j] += kDt / 6.0 * (k1x[j] + 2.0 * k2x[j] + 2.0 * k3x[j] + k4x[j]);
    y[j] += kDt / 6.0 * (k1y[j] + 2.0 * k2y[j] + 2.0 * k3y[j] + k4y[j]);
  }
}

// Anechoic mixing (Sec. 3.3.1) for planned action c at leader phase phi [rad, 0..2 pi],
// oscillator phases in table units u[j].
void mix(const PrimitiveModel& m, const SynthesisData& d, int c, double phi, const double* u, double* q) {
  const int a = planner::index(d.plan.actions[c].action);
  const int J = m.sources_action[a];
  const double s0 = std::cos(0.5 * phi);  // non-periodic source s_0 = cos(pi t / T)
  const double P = m.phase_size;
  for (int i = 0; i < m.nj; ++i) {
    const double* w = d.weights[c][i];
    double v = w[0] + w[1] * s0;
    for (int j = 0; j < J; ++j) {
      double uj = u[j] - m.delay_units[a][i][j];  // delay = rotation by omega tau
      if (uj < 0) uj += P;
      v += w[2 + j] * table_at(m.phase_table[j], m.phase_size, uj);
    }
    q[i] = v;
  }
}

// Cholesky solve of the (n x n) SPD system G g = e_0, n <= 9.
bool solve_first_column(double G[capacity::kMaxTaskParameters + 1][capacity::kMaxTaskParameters + 1], int n,
                        double* g) {
  double L[capacity::kMaxTaskParameters + 1][capacity::kMaxTaskParameters + 1] = {};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = G[i][j];
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      if (i == j) {
        if (!(s > 0)) return false;
        L[i][i] = std::sqrt(s);
      } else {
        L[i][j] = s / L[j][j];
      }
    }
  double z[capacity::kMaxTaskParameters + 1];
  for (int i = 0; i < n; ++i) {
    double s = i == 0 ? 1.0 : 0.0;
    for (int k = 0; k < i; ++k) s -= L[i][k] * z[k];
    z[i] = s / L[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = z[i];
    for (int k = i + 1; k < n; ++k) s -= L[k][i] * g[k];
    g[i] = s / L[i][i];
  }
  return true;
}

// The structure the synthesis relies on: 1..kMaxPlannedSteps actions of known kinds, each
// starting one action period after the previous one (the period of this table), with the
// task parameters the action's LWLR memory expects.
PrimitiveStatus check_plan(const PrimitiveModel& m, const planner::Plan& p) {
  if (p.count < 1 || p.count > capacity::kMaxPlannedSteps) return PrimitiveStatus::plan_invalid;
  const std::uint32_t tpa = ticks_per_action(m);
  for (int c = 0; c < p.count; ++c) {
    const planner::PlannedAction& a = p.actions[c];
    const int k = planner::index(a.action);
    if (k < 0 || k >= kActions || a.start_tick != static_cast<std::uint32_t>(c) * tpa)
      return PrimitiveStatus::plan_invalid;
    if (a.param_count != m.lwlr_params[k]) return PrimitiveStatus::value_out_of_range;
  }
  if (p.total_ticks != static_cast<std::uint32_t>(p.count) * tpa) return PrimitiveStatus::plan_invalid;
  return PrimitiveStatus::ok;
}

bool same_action(const planner::PlannedAction& a, const planner::PlannedAction& b) {
  if (a.action != b.action || a.step_length != b.step_length || a.start_x != b.start_x ||
      a.start_tick != b.start_tick || a.param_count != b.param_count)
    return false;
  for (int k = 0; k < a.param_count; ++k)
    if (a.params[k] != b.params[k]) return false;
  return true;
}

void weights_from(const PrimitiveModel& m, SynthesisData& d, int first) {
  for (int k = first; k < d.plan.count; ++k) {
    const planner::PlannedAction& a = d.plan.actions[k];
    lwlr_weights(m, a.action, a.params, d.lwlr_kernel, d.weights[k]);
  }
}

// Forward pelvis speed of planned action c at phase u in [0, 1]: v = L_prev a(u) + L b(u).
double pelvis_speed(const PrimitiveModel& m, const planner::Plan& p, int c, double u) {
  const planner::PlannedAction& act = p.actions[c];
  const int a = planner::index(act.action);
  const double l_prev = c > 0 ? p.actions[c - 1].step_length : act.step_length;
  return act.step_length * profile(m.pelvis_speed[a], m.pelvis_size, u) +
         l_prev * profile(m.pelvis_speed_prev[a], m.pelvis_size, u);
}

void reset_state(const PrimitiveModel& m, SynthesisData& d) {
  for (int j = 0; j < m.sources; ++j) d.osc_x[j] = 1.0, d.osc_y[j] = 0.0;
  d.leader_phase = 0;
  d.tick = 0;
  d.offset_active = false;
  d.has_output = false;
  d.rate_limited_ticks = 0;
  d.position_limited_ticks = 0;
  d.pelvis_x = 0;
  d.v_ref = d.omega_ref = 0;
  d.action_index = 0;
  for (int i = 0; i < capacity::kMaxJoints; ++i) d.offset[i] = 0;
  d.offset_v = 0;
}

double residual_scale(const PrimitiveModel& m, const SynthesisData& d, std::uint32_t tick) {
  if (!d.offset_active) return 0.0;
  return 1.0 - smoothstep5((tick - d.offset_tick) * kDt / m.blend_time);
}

void add_jump(const PrimitiveModel& m, SynthesisData& d, const double* q_old, const double* q_new) {
  const double r = residual_scale(m, d, d.tick);
  for (int i = 0; i < m.nj; ++i) d.offset[i] = r * d.offset[i] + (q_old[i] - q_new[i]);
  d.offset_tick = d.tick;
  d.offset_active = true;
}

void phase_units(const PrimitiveModel& m, const SynthesisData& d, double* u) {
  const double scale = m.phase_size / kTwoPi;
  for (int j = 0; j < m.sources; ++j) {
    double th = std::atan2(d.osc_y[j], d.osc_x[j]);
    if (th < 0) th += kTwoPi;
    u[j] = th * scale;
  }
}

double action_phase(const PrimitiveModel& m, const SynthesisData& d, int c) {
  (void)m;
  const double phi = d.leader_phase - kTwoPi * c;
  return phi < 0 ? 0.0 : (phi > kTwoPi ? kTwoPi : phi);
}

}  // namespace

double source_value(const PrimitiveModel& model, int j, double theta) {
  double u = theta / kTwoPi * model.phase_size;
  u -= std::floor(u / model.phase_size) * model.phase_size;
  if (u >= model.phase_size) u -= model.phase_size;
  return table_at(model.phase_table[j], model.phase_size, u);
}

// Locally weighted linear regression (Atkeson et al. 1997): a Gaussian kernel around the
// query, an affine model fit by weighted least squares, its value at the query.
void lwlr_weights(const PrimitiveModel& m, planner::Action action, const double* query, double* kernel,
                  double (*out)[kMaxWeightsPerJoint]) {
  const int a = planner::index(action);
  const int n = m.lwlr_count[a], P = m.lwlr_params[a], J = m.sources_action[a];
  double x[capacity::kMaxTaskParameters];
  for (int k = 0; k < P; ++k) {  // no extrapolation outside the demonstrated range
    const double v = query[k];
    x[k] = v < m.lwlr_min[a][k] ? m.lwlr_min[a][k] : (v > m.lwlr_max[a][k] ? m.lwlr_max[a][k] : v);
  }
  double dmin = 1e300;
  for (int e = 0; e < n; ++e) {
    double s = 0;
    for (int k = 0; k < P; ++k) {
      const double z = (m.lwlr_x[a][e][k] - x[k]) / m.lwlr_bandwidth[a][k];
      s += z * z;
    }
    kernel[e] = s;
    dmin = s < dmin ? s : dmin;
  }
  double G[capacity::kMaxTaskParameters + 1][capacity::kMaxTaskParameters + 1] = {};
  double sum = 0;
  for (int e = 0; e < n; ++e) {
    kernel[e] = std::exp(-0.5 * (kernel[e] - dmin));  // shifted: scale-free, never underflows
    sum += kernel[e];
    double z[capacity::kMaxTaskParameters + 1];
    z[0] = 1.0;
    for (int k = 0; k < P; ++k) z[k + 1] = (m.lwlr_x[a][e][k] - x[k]) / m.lwlr_bandwidth[a][k];
    for (int r = 0; r <= P; ++r)
      for (int c = 0; c <= P; ++c) G[r][c] += kernel[e] * z[r] * z[c];
  }
  // Ridge on the slopes keeps the fit defined where the data are one-sided.
  for (int k = 1; k <= P; ++k) G[k][k] += 1e-3 * sum;
  double g[capacity::kMaxTaskParameters + 1] = {};
  if (!solve_first_column(G, P + 1, g)) {
    g[0] = 1.0 / sum;
    for (int k = 1; k <= P; ++k) g[k] = 0;
  }
  const int per_joint = 2 + J;
  for (int i = 0; i < m.nj; ++i)
    for (int w = 0; w < per_joint; ++w) out[i][w] = 0;
  const tables::TableSection& Y = m.lwlr_weights[a];
  for (int e = 0; e < n; ++e) {
    double coef = g[0];
    for (int k = 0; k < P; ++k) coef += g[k + 1] * (m.lwlr_x[a][e][k] - x[k]) / m.lwlr_bandwidth[a][k];
    coef *= kernel[e];
    double row[capacity::kMaxJoints * kMaxWeightsPerJoint];
    Y.copy_f64(row, static_cast<std::uint32_t>(m.nj * per_joint), static_cast<std::uint32_t>(e * m.nj * per_joint));
    for (int i = 0; i < m.nj; ++i)
      for (int w = 0; w < per_joint; ++w) out[i][w] += coef * row[i * per_joint + w];
  }
}

PrimitiveStatus start_plan(const PrimitiveModel& m, const planner::Plan& plan, SynthesisData& d) {
  if (m.nj == 0) return PrimitiveStatus::not_ready;
  const PrimitiveStatus st = check_plan(m, plan);
  if (st != PrimitiveStatus::ok) return st;
  reset_state(m, d);
  if (&plan != &d.plan) d.plan = plan;
  weights_from(m, d, 0);
  return PrimitiveStatus::ok;
}

PrimitiveStatus update_plan(const PrimitiveModel& m, const planner::Plan& plan, SynthesisData& d) {
  if (m.nj == 0 || d.plan.count == 0) return PrimitiveStatus::not_ready;
  const PrimitiveStatus st = check_plan(m, plan);
  if (st != PrimitiveStatus::ok) return st;
  // Actions started by now: the current one and those before it.
  const std::uint32_t current = d.tick / ticks_per_action(m);
  const int started =
      current >= static_cast<std::uint32_t>(d.plan.count) ? d.plan.count : static_cast<int>(current) + 1;
  if (plan.count < started) return PrimitiveStatus::plan_mismatch;
  for (int c = 0; c < started; ++c)
    if (!same_action(plan.actions[c], d.plan.actions[c])) return PrimitiveStatus::plan_mismatch;
  int first = started;  // the first action whose weights change
  while (first < plan.count && first < d.plan.count && same_action(plan.actions[first], d.plan.actions[first])) ++first;
  if (&plan != &d.plan) d.plan = plan;
  weights_from(m, d, first);
  return PrimitiveStatus::ok;
}

PrimitiveStatus synthesize_tick(const PrimitiveModel& m, SynthesisData& d) {
  if (m.nj == 0 || d.plan.count == 0) return PrimitiveStatus::not_ready;
  if (d.tick >= d.plan.total_ticks) return PrimitiveStatus::not_ready;
  const std::uint32_t tpa = ticks_per_action(m);
  const int c = static_cast<int>(d.tick / tpa);
  double u[capacity::kMaxSources];
  phase_units(m, d, u);
  const double phi = action_phase(m, d, c);
  double q[capacity::kMaxJoints];
  mix(m, d, c, phi, u, q);
  if (c > 0 && d.tick % tpa == 0) {  // action boundary: the old action's end -> blended
    double q_old[capacity::kMaxJoints];
    mix(m, d, c - 1, kTwoPi, u, q_old);
    const double r_before = residual_scale(m, d, d.tick);
    d.offset_v = r_before * d.offset_v + pelvis_speed(m, d.plan, c - 1, 1.0) - pelvis_speed(m, d.plan, c, 0.0);
    add_jump(m, d, q_old, q);
  }
  const double r = residual_scale(m, d, d.tick);
  if (d.offset_active && r <= 0) d.offset_active = false;
  bool rate_limited = false, position_limited = false;
  for (int i = 0; i < m.nj; ++i) {
    double v = q[i] + (d.offset_active ? r * d.offset[i] : 0.0);
    if (v < m.lower[i]) v = m.lower[i], position_limited = true;
    if (v > m.upper[i]) v = m.upper[i], position_limited = true;
    if (d.has_output) {
      const double step = m.vmax[i] * kDt;
      if (v > d.q[i] + step) v = d.q[i] + step, rate_limited = true;
      if (v < d.q[i] - step) v = d.q[i] - step, rate_limited = true;
    }
    d.q[i] = v;
  }
  d.rate_limited_ticks += rate_limited;
  d.position_limited_ticks += position_limited;
  d.has_output = true;
  d.action_index = c;
  // Pelvis references (Sec. 3.2: velocities in the horizontal plane and yaw rate).
  const int a = planner::index(d.plan.actions[c].action);
  const double uphase = phi / kTwoPi;
  d.v_ref = pelvis_speed(m, d.plan, c, uphase) + (d.offset_active ? r * d.offset_v : 0.0);
  d.omega_ref = profile(m.pelvis_yaw_rate[a], m.pelvis_size, uphase);
  d.pelvis_x += d.v_ref * kDt;
  // Advance the canonical dynamics; the leader's unwrapped phase times s_0.
  const double th_old = u[0] * (kTwoPi / m.phase_size);  // leader phase in [0, 2 pi), from phase_units
  rk4_step(m, d.osc_x, d.osc_y);
  double dth = std::atan2(d.osc_y[0], d.osc_x[0]) - th_old;
  if (dth < -kPi) dth += kTwoPi;
  if (dth > kPi) dth -= kTwoPi;
  d.leader_phase += dth;
  ++d.tick;
  return PrimitiveStatus::ok;
}

}  // namespace walkreach::primitives
