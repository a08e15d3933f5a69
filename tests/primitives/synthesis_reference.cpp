#include "tests/primitives/synthesis_reference.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace walkreach::primitives {
namespace {

constexpr double kPi = 3.14159265358979323846;

// LWLR by weighted least squares with Eigen: beta = (Z' A Z + ridge)^-1 Z' A Y, value at
// the query = beta row 0 (the affine model is centred on the query).
Eigen::MatrixXd lwlr(const PrimitiveModel& m, int a, const double* query) {
  const int n = m.lwlr_count[a], P = m.lwlr_params[a];
  // the query is clamped into the range spanned by the memory
  std::vector<double> x(query, query + P);
  for (int k = 0; k < P; ++k) {
    double lo = m.lwlr_x[a][0][k], hi = lo;
    for (int e = 1; e < n; ++e) lo = std::min(lo, m.lwlr_x[a][e][k]), hi = std::max(hi, m.lwlr_x[a][e][k]);
    x[k] = std::clamp(x[k], lo, hi);
  }
  const int cols = m.nj * (2 + m.sources_action[a]);
  Eigen::MatrixXd Z(n, P + 1), Y(n, cols);
  Eigen::VectorXd d2(n);
  for (int e = 0; e < n; ++e) {
    Z(e, 0) = 1;
    for (int k = 0; k < P; ++k) Z(e, k + 1) = (m.lwlr_x[a][e][k] - x[k]) / m.lwlr_bandwidth[a][k];
    d2(e) = Z.row(e).tail(P).squaredNorm();
    for (int c = 0; c < cols; ++c) Y(e, c) = m.lwlr_weights[a].f64(static_cast<std::uint32_t>(e * cols + c));
  }
  const Eigen::VectorXd k = (-0.5 * (d2.array() - d2.minCoeff())).exp();
  Eigen::MatrixXd G = Z.transpose() * k.asDiagonal() * Z;
  for (int p = 1; p <= P; ++p) G(p, p) += 1e-3 * k.sum();
  const Eigen::MatrixXd beta = G.llt().solve(Z.transpose() * k.asDiagonal() * Y);
  Eigen::MatrixXd w(m.nj, 2 + m.sources_action[a]);
  for (int i = 0; i < m.nj; ++i)
    for (int c = 0; c < w.cols(); ++c) w(i, c) = beta(0, i * w.cols() + c);
  return w;
}

// Cubic (Catmull-Rom) value of the periodic phase table at phase theta [rad].
double baked(const PrimitiveModel& m, int j, double theta) {
  const int P = m.phase_size;
  double u = std::fmod(theta, 2 * kPi);
  if (u < 0) u += 2 * kPi;
  u *= P / (2 * kPi);
  const int i = static_cast<int>(std::floor(u)) % P;
  const double f = u - std::floor(u);
  auto sample = [&](int k) { return m.phase_table[j][1 + (k + P) % P]; };  // guard offset 1
  const double p0 = sample(i - 1), p1 = sample(i), p2 = sample(i + 1), p3 = sample(i + 2);
  // Hermite form with Catmull-Rom tangents
  const double m1 = 0.5 * (p2 - p0), m2 = 0.5 * (p3 - p1);
  const double f2 = f * f, f3 = f2 * f;
  return (2 * f3 - 3 * f2 + 1) * p1 + (f3 - 2 * f2 + f) * m1 + (-2 * f3 + 3 * f2) * p2 + (f3 - f2) * m2;
}

}  // namespace

ReferenceTrajectory reference_synthesis(const PrimitiveModel& m, const planner::Plan& plan) {
  ReferenceTrajectory out;
  const double dt = 0.005;
  const int tpa = static_cast<int>(std::lround(m.period / dt));
  std::vector<Eigen::MatrixXd> W;
  for (int c = 0; c < plan.count; ++c)
    W.push_back(lwlr(m, planner::index(plan.actions[c].action), plan.actions[c].params));
  const int J = m.sources;
  // Oscillator states as complex numbers z = x + i y.
  std::vector<std::complex<double>> z(J, {1.0, 0.0});
  auto f = [&](const std::vector<std::complex<double>>& s) {
    std::vector<std::complex<double>> d(J);
    for (int j = 0; j < J; ++j) {
      d[j] = (1.0 - std::norm(s[j])) * s[j] + std::complex<double>(0, m.omega) * s[j];
      if (j > 0) d[j] += m.coupling * (s[0] - s[j]);
    }
    return d;
  };
  double lead = 0;  // unwrapped leader phase
  std::vector<double> offset(m.nj, 0.0), prev(m.nj, 0.0);
  int offset_start = -1;
  auto evaluate = [&](int c, double phi, std::vector<double>& q) {
    const int a = planner::index(plan.actions[c].action);
    q.assign(m.nj, 0.0);
    for (int i = 0; i < m.nj; ++i) {
      double v = W[c](i, 0) + W[c](i, 1) * std::cos(phi / 2);
      for (int j = 0; j < m.sources_action[a]; ++j)
        v += W[c](i, 2 + j) * baked(m, j, std::arg(z[j]) - m.delay_phase[a][i][j]);
      q[i] = v;
    }
  };
  auto fade = [&](int tick) {
    if (offset_start < 0) return 0.0;
    const double u = (tick - offset_start) * dt / m.blend_time;
    if (u >= 1) return 0.0;
    return 1.0 - (6 * std::pow(u, 5) - 15 * std::pow(u, 4) + 10 * std::pow(u, 3));
  };
  double offset_v = 0;
  // v = L_prev a(u) + L b(u), profiles linear in u on Pp samples
  auto speed = [&](int c, double u) {
    const int a = planner::index(plan.actions[c].action);
    const double x = std::clamp(u, 0.0, 1.0) * (m.pelvis_size - 1);
    const int i0 = std::min(static_cast<int>(x), m.pelvis_size - 2);
    const double fr = x - i0;
    const double b = (1 - fr) * m.pelvis_speed[a][i0] + fr * m.pelvis_speed[a][i0 + 1];
    const double pa = (1 - fr) * m.pelvis_speed_prev[a][i0] + fr * m.pelvis_speed_prev[a][i0 + 1];
    const double l_prev = c > 0 ? plan.actions[c - 1].step_length : plan.actions[c].step_length;
    return plan.actions[c].step_length * b + l_prev * pa;
  };
  const int total = plan.count * tpa;
  for (int tick = 0; tick < total; ++tick) {
    const int c = tick / tpa;
    const double phi = std::min(2 * kPi, std::max(0.0, lead - 2 * kPi * c));
    std::vector<double> q, q_old;
    evaluate(c, phi, q);
    if (c > 0 && tick % tpa == 0) {
      evaluate(c - 1, 2 * kPi, q_old);
      const double r = fade(tick);
      for (int i = 0; i < m.nj; ++i) offset[i] = r * offset[i] + q_old[i] - q[i];
      offset_v = r * offset_v + speed(c - 1, 1.0) - speed(c, 0.0);
      offset_start = tick;
    }
    const double r = fade(tick);
    for (int i = 0; i < m.nj; ++i) {
      double v = std::clamp(q[i] + r * offset[i], m.lower[i], m.upper[i]);
      if (tick > 0) v = std::clamp(v, prev[i] - m.vmax[i] * dt, prev[i] + m.vmax[i] * dt);
      q[i] = prev[i] = v;
    }
    out.q.push_back(q);
    const int a = planner::index(plan.actions[c].action);
    const double x = phi / (2 * kPi) * (m.pelvis_size - 1);
    const int i0 = std::min(static_cast<int>(x), m.pelvis_size - 2);
    const double fr = x - i0;
    out.v_ref.push_back(speed(c, phi / (2 * kPi)) + r * offset_v);
    out.omega_ref.push_back((1 - fr) * m.pelvis_yaw_rate[a][i0] + fr * m.pelvis_yaw_rate[a][i0 + 1]);
    // RK4
    const double before = std::arg(z[0]);
    auto k1 = f(z);
    std::vector<std::complex<double>> t(J);
    for (int j = 0; j < J; ++j) t[j] = z[j] + 0.5 * dt * k1[j];
    auto k2 = f(t);
    for (int j = 0; j < J; ++j) t[j] = z[j] + 0.5 * dt * k2[j];
    auto k3 = f(t);
    for (int j = 0; j < J; ++j) t[j] = z[j] + dt * k3[j];
    auto k4 = f(t);
    for (int j = 0; j < J; ++j) z[j] += dt / 6 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    lead += std::remainder(std::arg(z[0]) - before, 2 * kPi);
  }
  return out;
}

}  // namespace walkreach::primitives
