#include "sim/multibody_zmp.hpp"

namespace walkreach::sim {
namespace {

// Angular velocity [rad/s] (world) taking rotation a to rotation b over dt: log(b a^T) / dt.
Eigen::Vector3d angular_velocity(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double dt) {
  const Eigen::AngleAxisd aa(b * a.transpose());
  return aa.axis() * (aa.angle() / dt);
}

}  // namespace

MultibodyZmp::MultibodyZmp(const RobotDescription& robot, double gravity) : robot_(robot), gravity_(gravity) {
  for (auto& p : poses_) p.resize(robot.bodies.size());
  scratch_.resize(robot.bodies.size());
}

bool MultibodyZmp::add(const Eigen::Isometry3d& root_pose, const double* q, double dt, Eigen::Vector2d& zmp,
                       Eigen::Vector3d& com) {
  forward_kinematics(robot_, root_pose, q, scratch_);
  std::swap(poses_[0], poses_[1]);
  std::swap(poses_[1], poses_[2]);
  std::swap(poses_[2], scratch_);
  if (++count_ < 3) return false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero(), c_sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
    const Body& b = robot_.bodies[i];
    const Eigen::Vector3d c0 = poses_[0][i] * b.com, c1 = poses_[1][i] * b.com, c2 = poses_[2][i] * b.com;
    const Eigen::Vector3d a = (c2 - 2.0 * c1 + c0) / (dt * dt);
    const Eigen::Vector3d f = b.mass * (a + Eigen::Vector3d(0, 0, gravity_));
    // angular momentum about the body CoM at the two half steps, world frame
    const Eigen::Matrix3d& R0 = poses_[0][i].linear();
    const Eigen::Matrix3d& R1 = poses_[1][i].linear();
    const Eigen::Matrix3d& R2 = poses_[2][i].linear();
    const Eigen::Vector3d w_a = angular_velocity(R0, R1, dt), w_b = angular_velocity(R1, R2, dt);
    const Eigen::Matrix3d I_a = R0 * b.inertia * R0.transpose(), I_b = R2 * b.inertia * R2.transpose();
    const Eigen::Matrix3d I_1 = R1 * b.inertia * R1.transpose();
    const Eigen::Vector3d L_a = 0.5 * (I_a + I_1) * w_a, L_b = 0.5 * (I_1 + I_b) * w_b;
    force += f;
    moment += c1.cross(f) + (L_b - L_a) / dt;
    c_sum += b.mass * c1;
    mass += b.mass;
  }
  zmp = Eigen::Vector2d(-moment.y() / force.z(), moment.x() / force.z());
  com = c_sum / mass;
  return true;
}

}  // namespace walkreach::sim
