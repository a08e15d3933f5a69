// Multibody ZMP of a motion, from kinematics alone: forward kinematics of the URDF tree
// from the root pose and the joint positions, body accelerations and angular-momentum
// rates by central differences of equally spaced samples. It uses neither ODE's body
// states nor its contact forces, so comparing it with the measured ZMP checks the contact
// model, the F/T pipeline and the joint constraints together (tests/sim).
//
// ZMP on the ground plane z = 0 (Kajita et al., "Introduction to humanoid robotics",
// Sec. 3.4, eq. 3.43 generalised with angular momentum):
//   F = sum_i m_i (a_i + g e_z),  N_O = sum_i c_i x m_i (a_i + g e_z) + dL_i/dt
//   p_x = -N_y / F_z,  p_y = N_x / F_z
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "sim/robot_description.hpp"

namespace walkreach::sim {

class MultibodyZmp {
 public:
  explicit MultibodyZmp(const RobotDescription& robot, double gravity = 9.81);

  // Adds the sample at time k*dt (root link pose in the world, joint positions in
  // robot.joints order). From the third sample on, writes the ZMP [m] and CoM [m] of the
  // *previous* sample (central differences) and returns true.
  [[nodiscard]] bool add(const Eigen::Isometry3d& root_pose, const double* q, double dt, Eigen::Vector2d& zmp_previous,
           Eigen::Vector3d& com_previous);
  void reset() { count_ = 0; }

 private:
  const RobotDescription& robot_;
  double gravity_;
  int count_ = 0;
  std::vector<Eigen::Isometry3d> poses_[3];  // ring of link poses: [k-2], [k-1], [k]
  std::vector<Eigen::Isometry3d> scratch_;
};

}  // namespace walkreach::sim
