// The IK of the HRP-2 model (sim/robot/hrp2.urdf through the host model builder, as in
// tests/model) and targets made by forward kinematics of configurations near
// half-sitting: a feasible target set whose solution is known.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <memory>
#include <random>
#include <stdexcept>

#include "firmware/ik/ik.hpp"
#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/model/hrp2_fixture.hpp"

namespace walkreach::ik::test {

using model::ConfigVector;
using model::Model;

inline std::unique_ptr<IkModel> make_hrp2_ik(const IkConfig& config) {
  auto ik = std::make_unique<IkModel>();
  if (init_model(model::test::hrp2_model(), config, *ik) != IkStatus::ok) throw std::runtime_error("ik init_model");
  return ik;
}

inline const IkModel& hrp2_ik() {
  static const std::unique_ptr<IkModel> ik = make_hrp2_ik(IkConfig{});
  return *ik;
}

inline Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline void set_base(ConfigVector& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond quat(R);
  q.head<3>() = p;
  q[3] = quat.x();
  q[4] = quat.y();
  q[5] = quat.z();
  q[6] = quat.w();
}

// Half-sitting with every joint moved by up to `spread` rad (kept 0.02 rad inside the
// limits), the base anywhere within 1 m horizontally, its height +-3 cm and its attitude
// +-0.15 rad roll / pitch, any yaw.
inline ConfigVector random_near_half_sitting(const Model& m, std::mt19937_64& rng, double spread = 0.25) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ConfigVector q = m.half_sitting;
  for (int j = 0; j < m.n_joints; ++j) {
    const double lo = m.lower_limit[j] + 0.02, hi = m.upper_limit[j] - 0.02;
    q[7 + j] = std::clamp(q[7 + j] + spread * u(rng), lo, hi);
  }
  set_base(q, Eigen::Vector3d(u(rng), u(rng), m.half_sitting[2] + 0.03 * u(rng)),
           rpy(0.15 * u(rng), 0.15 * u(rng), 3.1 * u(rng)));
  return q;
}

struct FramePose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};

// Forward kinematics of a frame by the model (the model is checked against KDL in
// tests/model).
inline FramePose frame_pose(const Model& m, model::Data& d, const ConfigVector& q, int frame) {
  model::forward_kinematics(m, d, q);
  model::update_frame_placements(m, d);
  return {d.opf[frame], d.oRf[frame]};
}

// Every target of configuration q; hands active as asked, posture = q's joints.
struct Generated {
  ConfigVector q = ConfigVector::Zero();
  IkTargets targets;
  double posture[model::kMaxJoints] = {};
};

inline void fill_targets(const Model& m, const IkModel& ik, const ConfigVector& q, bool hands, Generated& g) {
  auto d = std::make_unique<model::Data>();
  g.q = q;
  model::forward_kinematics(m, *d, q);
  model::update_frame_placements(m, *d);
  const int rs = ik.leg[kRight].sole_frame, ls = ik.leg[kLeft].sole_frame;
  g.targets.right_sole = {d->opf[rs], d->oRf[rs]};
  g.targets.left_sole = {d->opf[ls], d->oRf[ls]};
  g.targets.right_hand = d->opf[ik.arm[kRight].hand_frame];
  g.targets.left_hand = d->opf[ik.arm[kLeft].hand_frame];
  g.targets.right_hand_active = hands;
  g.targets.left_hand_active = hands;
  const Eigen::Vector3d com = model::center_of_mass(m, *d, q);
  g.targets.com_x = com.x();
  g.targets.com_y = com.y();
  g.targets.waist_z = q[2];
  g.targets.waist_R = model::base_rotation(q);
  for (int j = 0; j < m.n_joints; ++j) g.posture[j] = q[7 + j];
  g.targets.posture = g.posture;
}

// Errors of q against the targets, recomputed here by forward kinematics.
struct Errors {
  double foot_p[2] = {}, foot_R[2] = {}, com = 0.0, waist_z = 0.0, waist_R = 0.0, hand[2] = {};
  double priority1() const {
    return std::max({foot_p[0], foot_p[1], foot_R[0], foot_R[1], com, waist_z, waist_R});
  }
};

inline double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

inline Errors errors_of(const Model& m, const IkModel& ik, const IkTargets& t, const ConfigVector& q) {
  auto d = std::make_unique<model::Data>();
  Errors e;
  model::forward_kinematics(m, *d, q);
  model::update_frame_placements(m, *d);
  const Pose* soles[2] = {&t.right_sole, &t.left_sole};
  const Eigen::Vector3d* hands[2] = {&t.right_hand, &t.left_hand};
  for (int s = 0; s < 2; ++s) {
    const int f = ik.leg[s].sole_frame;
    e.foot_p[s] = (d->opf[f] - soles[s]->p).norm();
    e.foot_R[s] = angle_between(soles[s]->R, d->oRf[f]);
    e.hand[s] = (d->opf[ik.arm[s].hand_frame] - *hands[s]).norm();
  }
  const Eigen::Vector3d com = model::center_of_mass(m, *d, q);
  e.com = std::hypot(com.x() - t.com_x, com.y() - t.com_y);
  e.waist_z = std::fabs(q[2] - t.waist_z);
  e.waist_R = angle_between(t.waist_R, model::base_rotation(q));
  return e;
}

}  // namespace walkreach::ik::test
