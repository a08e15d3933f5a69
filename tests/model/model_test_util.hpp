// Test helpers that need only the firmware model: random states, the relative error, and
// the integration of a configuration along (v, a) on the floating-base manifold.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "firmware/model/model.hpp"

namespace walkreach::model::test {

// A random state: base anywhere near the origin with any orientation, joints within
// their limits, velocities and accelerations of a fast motion.
struct State {
  ConfigVector q = ConfigVector::Zero();
  TangentVector v = TangentVector::Zero();
  TangentVector a = TangentVector::Zero();
};

inline State random_state(const Model& model, std::mt19937_64& rng, double speed = 2.0, double accel = 10.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s;
  s.q.head<3>() = Vector3(u(rng), u(rng), 0.5 + u(rng));
  Eigen::Quaterniond quat(u(rng), u(rng), u(rng), u(rng));
  if (quat.norm() < 1e-3) quat = Eigen::Quaterniond::Identity();
  quat.normalize();
  s.q[3] = quat.x();
  s.q[4] = quat.y();
  s.q[5] = quat.z();
  s.q[6] = quat.w();
  for (int j = 0; j < model.n_joints; ++j) {
    const double lo = std::max(model.lower_limit[j], -3.2), hi = std::min(model.upper_limit[j], 3.2);
    s.q[7 + j] = lo + (hi - lo) * 0.5 * (1.0 + u(rng));
  }
  for (int k = 0; k < model.nv; ++k) {
    s.v[k] = speed * u(rng);
    s.a[k] = accel * u(rng);
  }
  return s;
}

// Relative error ||a - b||_inf / max(||b||_inf, floor).
template <typename A, typename B>
double relative_error(const A& a, const B& b, double floor = 1.0) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), floor);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}


// q(t) for v(t) = v + a t over [0, dt] by RK4 (base: p' = R v_lin, quat' = quat (0, w) / 2).
inline ConfigVector integrate(const Model& m, const ConfigVector& q0, const TangentVector& v, const TangentVector& a,
                       double dt, int steps = 8) {
  auto deriv = [&](const ConfigVector& q, double t) {
    ConfigVector d = ConfigVector::Zero();
    const TangentVector vt = v + a * t;
    const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
    d.head<3>() = quat.toRotationMatrix() * vt.head<3>();
    const Eigen::Quaterniond w(0.0, vt[3], vt[4], vt[5]);
    const Eigen::Quaterniond qd = quat * w;
    d[3] = 0.5 * qd.x();
    d[4] = 0.5 * qd.y();
    d[5] = 0.5 * qd.z();
    d[6] = 0.5 * qd.w();
    d.segment(7, m.n_joints) = vt.segment(6, m.n_joints);
    return d;
  };
  ConfigVector q = q0;
  const double h = dt / steps;
  for (int s = 0; s < steps; ++s) {
    const double t = s * h;
    const ConfigVector k1 = deriv(q, t);
    const ConfigVector k2 = deriv(q + 0.5 * h * k1, t + 0.5 * h);
    const ConfigVector k3 = deriv(q + 0.5 * h * k2, t + 0.5 * h);
    const ConfigVector k4 = deriv(q + h * k3, t + h);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  q.segment<4>(3).normalize();
  return q;
}

inline TangentVector velocity_at(const TangentVector& v, const TangentVector& a, double t) { return v + a * t; }

}  // namespace walkreach::model::test
