// The firmware model's multibody ZMP (firmware/model, floating-base RNEA) of a simulated
// motion, for tests/sim and bench_sim. Timing: ODE computes the constraint forces of step
// k-1 -> k on the state (q, v) at k-1 and v_k = v_{k-1} + h a; so the wrench read after
// step k belongs to RNEA(q_{k-1}, v_{k-1}, a = (v_k - v_{k-1}) / h).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/model/zmp.hpp"
#include "host/model/urdf_model.hpp"
#include "sim/simulation.hpp"

namespace walkreach::sim::testing {

class ModelZmp {
 public:
  ModelZmp(const std::string& urdf, const Simulation& sim)
      : model_(host::load_model_image(host::build_model_table(host::parse_urdf_file(urdf)), urdf)),
        data_(std::make_unique<model::Data>()) {
    for (const std::string& n : sim.config().joint_names) {
      const int j = model::find_joint(*model_, n.c_str());
      if (j < 0) throw std::runtime_error("joint " + n + " not in the firmware model");
      joint_of_.push_back(j);
    }
    convert(sim.sensors(), previous_);
  }
  const model::Model& model() const { return *model_; }

  // After each physics step: the model's ZMP [m] for the step just taken.
  bool after_step(const SimSensors& s, double h, Eigen::Vector3d& zmp) {
    convert(s, current_);
    model::TangentVector a = model::TangentVector::Zero();
    a.head(model_->nv) = (current_.v.head(model_->nv) - previous_.v.head(model_->nv)) / h;
    const bool ok = model::multibody_zmp(*model_, *data_, previous_.q, previous_.v, a, 0.0, zmp) == model::ModelStatus::ok;
    previous_ = current_;
    return ok;
  }

 private:
  struct State {
    model::ConfigVector q = model::ConfigVector::Zero();
    model::TangentVector v = model::TangentVector::Zero();
  };
  // model.hpp conventions: base position, quaternion (x, y, z, w), joints; base velocities in the base frame
  void convert(const SimSensors& s, State& out) const {
    const Eigen::Matrix3d R = s.root_pose.linear();
    const Eigen::Quaterniond quat(R);
    out.q.head<3>() = s.root_pose.translation();
    out.q[3] = quat.x(), out.q[4] = quat.y(), out.q[5] = quat.z(), out.q[6] = quat.w();
    out.v.head<3>() = R.transpose() * s.root_linear_velocity;
    out.v.segment<3>(3) = R.transpose() * s.root_angular_velocity;
    for (std::size_t i = 0; i < joint_of_.size(); ++i) {
      out.q[7 + joint_of_[i]] = s.q[i];
      out.v[6 + joint_of_[i]] = s.dq[i];
    }
  }
  std::unique_ptr<model::Model> model_;
  std::unique_ptr<model::Data> data_;
  std::vector<int> joint_of_;
  State previous_, current_;
};

}  // namespace walkreach::sim::testing
