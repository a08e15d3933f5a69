// The HRP-2 model as the tests see it: sim/robot/hrp2.urdf -> host URDF reader -> model
// table -> firmware load_model(). Built once per test binary.
#pragma once

#include <algorithm>
#include <memory>
#include <random>
#include <string>

#include "firmware/model/model.hpp"
#include "host/model/urdf_model.hpp"

namespace walkreach::model::test {

inline const std::string& hrp2_urdf_path() {
  static const std::string path = WALKREACH_HRP2_URDF;
  return path;
}

inline const Model& hrp2_model() {
  static const std::unique_ptr<Model> model = [] {
    const host::RobotDescription robot = host::parse_urdf_file(hrp2_urdf_path());
    return host::load_model_image(host::build_model_table(robot), hrp2_urdf_path());
  }();
  return *model;
}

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

}  // namespace walkreach::model::test
