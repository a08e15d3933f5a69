// Model building of the simulator (docs/sim.md "Model", "Speed"): the driven joints and
// the creation posture, the named frames (feet, force sensors, hands, grippers, IMU), the
// compound joints with their lumped bodies, and the placement of the robot on the ground.
// Pure kinematics: no ODE object is made here (ode_world.cpp does that).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/simulation_impl.hpp"

namespace walkreach::sim {
namespace {

// Rotationally symmetric about `axis` through the link origin: CoM on the axis, the
// inertia unchanged by a rotation about it.
bool invariant_about(const Body& b, const Eigen::Vector3d& axis) {
  if (b.com.cross(axis).norm() > 1e-9) return false;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  return (R * b.inertia * R.transpose() - b.inertia).norm() <= 1e-9 * (1.0 + b.inertia.norm());
}

// |R I R^T - I| for a quarter turn R about `axis` [kg m^2]; 0: invariant about the axis.
double anisotropy_about(const Body& b, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * M_PI, axis).toRotationMatrix();
  return (R * b.inertia * R.transpose() - b.inertia).norm();
}

// The joint frame is the parent link frame (co-located with the parent's own joint).
bool at_link_origin(const Joint& j) {
  return j.origin.translation().norm() <= 1e-12 && j.origin.linear().isIdentity(1e-12);
}

// Lumps link M's inertial (already lumped ones included) into `into` (parallel-axis
// theorem); M's URDF shapes ride on `into`, M's ODE body is `into`'s.
void lump(Simulation::Impl& m, const RobotDescription& robot, int M, int into, const Eigen::Isometry3d& m_in_into) {
  const Body& mb = m.lumped[static_cast<std::size_t>(M)];
  Body& t = m.lumped[static_cast<std::size_t>(into)];
  const Eigen::Vector3d c2 = m_in_into * mb.com;
  const Eigen::Matrix3d I2 = m_in_into.linear() * mb.inertia * m_in_into.linear().transpose();
  const double m1 = t.mass, m2 = mb.mass, mt = m1 + m2;
  const Eigen::Vector3d c = (m1 * t.com + m2 * c2) / mt;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  t.inertia = t.inertia + shift(m1, t.com - c) + I2 + shift(m2, c2 - c);
  t.com = c;
  t.mass = mt;
  for (Shape sh : robot.bodies[static_cast<std::size_t>(M)].shapes) {
    sh.pose = m_in_into * sh.pose;
    t.shapes.push_back(sh);
  }
  m.owner[static_cast<std::size_t>(M)] = into;
  m.lumped[static_cast<std::size_t>(M)].mass = 0.0;
}

}  // namespace

// The driven joints in the caller's order (joint_map_) and the creation posture of every
// movable joint (undriven ones at 0).
void Simulation::order_joints() {
  Impl& m = *impl_;
  if (config_.joint_names.empty())
    for (const Joint& j : robot_.joints) config_.joint_names.push_back(j.name);
  const std::size_t nj = config_.joint_names.size();
  for (const std::string& jn : config_.joint_names) {
    const int idx = robot_.find_joint(jn);
    if (idx < 0) throw std::runtime_error("joint '" + jn + "' is not a movable joint of the URDF");
    joint_map_.push_back(idx);
  }
  if (!config_.servos.empty() && config_.servos.size() != nj)
    throw std::runtime_error("servo parameter count differs from the joint count");
  if (!config_.initial_q.empty() && config_.initial_q.size() != nj)
    throw std::runtime_error("initial posture size differs from the joint count");
  // joint positions at creation (all movable joints; undriven ones at 0)
  m.q0.assign(robot_.joints.size(), 0.0);
  for (std::size_t i = 0; i < nj; ++i)
    if (!config_.initial_q.empty()) m.q0[static_cast<std::size_t>(joint_map_[i])] = config_.initial_q[i];
}

// Every frame is optional (a test URDF may have none): an empty name disables the feature.
void Simulation::find_frames() {
  Impl& m = *impl_;
  auto frame = [&](const std::string& fname, const char* what) -> const Frame& {
    const Frame* f = robot_.find_frame(fname);
    if (!f) throw std::runtime_error(std::string(what) + " frame '" + fname + "' is not a link of the URDF");
    return *f;
  };
  for (int k = 0; k < 2; ++k) {
    if (!config_.sole_frames[k].empty()) {
      const Frame& sole = frame(config_.sole_frames[k], "sole");
      m.foot_body[k] = sole.body;
      m.sole_in_body[k] = sole.pose;
    }
    if (!config_.ft_frames[k].empty()) {
      const Frame& ft = frame(config_.ft_frames[k], "force sensor");
      m.ft_body[k] = ft.body;
      m.ft_in_body[k] = ft.pose;
      m.ft_joint[k] = robot_.bodies[static_cast<std::size_t>(ft.body)].joint;
      if (m.ft_joint[k] < 0) throw std::runtime_error("force sensor frame on the root body: no joint to measure");
    }
    if (!config_.hand_frames[k].empty()) {
      const Frame& hand = frame(config_.hand_frames[k], "hand");
      m.hand_body[k] = hand.body;
      m.hand_in_body[k] = hand.pose;
    }
    if (!config_.gripper_joints[k].empty()) {
      auto it = std::find(config_.joint_names.begin(), config_.joint_names.end(), config_.gripper_joints[k]);
      if (it == config_.joint_names.end()) throw std::runtime_error("gripper joint '" + config_.gripper_joints[k] + "' not driven");
      m.gripper[k] = static_cast<int>(it - config_.joint_names.begin());
    }
  }
  // The fingers are not modelled (docs/sim.md "Scene and grasp"): the hand's and the
  // gripper's collision boxes (the links' equivalent boxes, 5.6 x 7 x 14 cm at the wrist)
  // are thicker than the fingers that close around the handle bar or the object, and do
  // not collide with the bar, its posts, the drawer front they stand on, or the object.
  m.hand_link.assign(robot_.bodies.size(), 0);
  for (int k = 0; k < 2; ++k)
    for (std::size_t b = 0; b < robot_.bodies.size() && m.hand_body[k] >= 0; ++b)
      if (static_cast<int>(b) == m.hand_body[k] || robot_.bodies[b].parent == m.hand_body[k]) m.hand_link[b] = 1;
  m.imu_body = 0;  // no IMU frame: the root link origin
  if (!config_.imu_frame.empty()) {
    const Frame& imu = frame(config_.imu_frame, "IMU");
    m.imu_body = imu.body;
    m.imu_in_body = imu.pose;
  }
}

// Compound joints and lumped bodies (SimConfig::compound_joints, SimConfig::ball_joints).
void Simulation::build_compound_joints() {
  Impl& m = *impl_;
  const std::size_t nb = robot_.bodies.size();
  m.owner.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) m.owner[i] = static_cast<int>(i);
  m.lumped = robot_.bodies;
  m.slot.assign(robot_.joints.size(), 0);
  m.ball_of.assign(robot_.joints.size(), -1);
  m.ball_axis.assign(robot_.joints.size(), -1);
  m.ode_child.resize(robot_.joints.size());
  m.ode_parent.resize(robot_.joints.size());
  for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
    m.ode_child[ji] = robot_.joints[ji].child_body;
    m.ode_parent[ji] = robot_.joints[ji].parent_body;
  }
  if (config_.compound_joints) {
    std::vector<int> children(nb, 0);
    for (std::size_t i = 1; i < nb; ++i) ++children[static_cast<std::size_t>(robot_.bodies[i].parent)];
    std::vector<int> frames_on(nb, 0);
    for (const Frame& f : robot_.frames) ++frames_on[static_cast<std::size_t>(f.body)];
    auto revolute_free = [&](int ji) {
      const Joint& j = robot_.joints[static_cast<std::size_t>(ji)];
      return j.kind != Joint::Kind::prismatic && m.slot[static_cast<std::size_t>(ji)] == 0;
    };
    // Ball compounds first (SimConfig::ball_joints): j1 (parent P -> M1), j2 (M1 -> M2),
    // j3 (M2 -> C), co-located, axes u1 _|_ u2 _|_ u3 _|_ u1 (all in M1's frame at q2 = 0, as j2
    // and j3 sit at their link origins). M1 turns with P about u1 and is lumped into P; M2
    // turns with C about u3 and is lumped into C. M2 must be symmetric about u3 (exact); M1
    // needs its centre of mass on u1, its inertia is kept at the creation orientation.
    for (std::size_t j3 = 0; config_.ball_joints && j3 < robot_.joints.size(); ++j3) {
      const Joint& c3 = robot_.joints[j3];
      const int M2 = c3.parent_body;
      if (M2 <= 0 || !revolute_free(static_cast<int>(j3)) || !at_link_origin(c3)) continue;
      const int j2 = robot_.bodies[static_cast<std::size_t>(M2)].joint;
      const Joint& c2 = robot_.joints[static_cast<std::size_t>(j2)];
      const int M1 = c2.parent_body;
      if (M1 <= 0 || !revolute_free(j2) || !at_link_origin(c2)) continue;
      const int j1 = robot_.bodies[static_cast<std::size_t>(M1)].joint;
      const Joint& c1 = robot_.joints[static_cast<std::size_t>(j1)];
      if (!revolute_free(j1)) continue;
      const Eigen::Vector3d u1 = c1.axis.normalized(), u2 = c2.axis.normalized(), u3 = c3.axis.normalized();
      if (std::fabs(u1.dot(u2)) > 1e-9 || std::fabs(u2.dot(u3)) > 1e-9 || std::fabs(u1.dot(u3)) > 1e-9) continue;
      if (children[static_cast<std::size_t>(M1)] != 1 || frames_on[static_cast<std::size_t>(M1)] != 1 ||
          children[static_cast<std::size_t>(M2)] != 1 || frames_on[static_cast<std::size_t>(M2)] != 1)
        continue;
      if (!(c2.upper > c2.lower) || std::max(std::fabs(c2.lower), std::fabs(c2.upper)) > config_.ball_max_middle_angle)
        continue;  // away from gimbal lock over the whole range
      const int P = c1.parent_body, C = c3.child_body;
      if (m.owner[static_cast<std::size_t>(P)] != P || m.owner[static_cast<std::size_t>(C)] != C) continue;
      const Body& b1 = m.lumped[static_cast<std::size_t>(M1)];
      const Body& b2 = m.lumped[static_cast<std::size_t>(M2)];
      if (b1.com.cross(u1).norm() > 1e-9 || !invariant_about(b2, u3)) continue;
      BallTriple triple;
      triple.joints[0] = c1.name, triple.joints[1] = c2.name, triple.joints[2] = c3.name;
      triple.lumping_error = anisotropy_about(b1, u1);
      lump(m, robot_, M1, P, c1.origin * joint_motion(c1, m.q0[static_cast<std::size_t>(j1)]));
      lump(m, robot_, M2, C, Eigen::Isometry3d::Identity());  // same origin; symmetric about u3
      BallCompound bc;
      bc.joint[0] = j1, bc.joint[1] = j2, bc.joint[2] = static_cast<int>(j3);
      bc.parent = P, bc.child = C;
      bc.frame_in_parent = c1.origin.linear();
      bc.u[0] = u1, bc.u[1] = u2, bc.u[2] = u3;
      bc.sign2 = u2.dot(u1.cross(u3)) > 0 ? 1.0 : -1.0;
      const int index = static_cast<int>(m.balls.size());
      for (int k = 0; k < 3; ++k) {
        const std::size_t jk = static_cast<std::size_t>(bc.joint[k]);
        m.slot[jk] = 3;
        m.ball_of[jk] = index;
        m.ball_axis[jk] = k;
        m.ode_child[jk] = C;
        m.ode_parent[jk] = P;
      }
      m.balls.push_back(bc);
      compound_balls_.push_back(triple);
    }
    for (std::size_t jb = 0; jb < robot_.joints.size(); ++jb) {
      const Joint& b = robot_.joints[jb];
      const int M = b.parent_body;
      if (M <= 0 || b.kind == Joint::Kind::prismatic || m.slot[jb] != 0) continue;
      const int ja = robot_.bodies[static_cast<std::size_t>(M)].joint;
      const Joint& a = robot_.joints[static_cast<std::size_t>(ja)];
      if (a.kind == Joint::Kind::prismatic || m.slot[static_cast<std::size_t>(ja)] != 0) continue;
      if (!at_link_origin(b)) continue;  // co-located
      if (std::fabs(a.axis.dot(b.axis)) > 1e-9) continue;  // perpendicular (both in M's frame)
      if (children[static_cast<std::size_t>(M)] != 1 || frames_on[static_cast<std::size_t>(M)] != 1) continue;
      const Body& mb = robot_.bodies[static_cast<std::size_t>(M)];
      int into = -1;
      Eigen::Isometry3d m_in_into = Eigen::Isometry3d::Identity();
      if (invariant_about(mb, b.axis)) {
        into = b.child_body;  // M turns with the child about b's axis: indistinguishable
      } else if (invariant_about(mb, a.axis)) {
        into = a.parent_body;  // M turns with the parent about a's axis
        m_in_into = a.origin;
      }
      if (into < 0 || m.owner[static_cast<std::size_t>(into)] != into) continue;
      lump(m, robot_, M, into, m_in_into);
      m.slot[jb] = 1;                          // axis 1: b's axis, on b's child (body1)
      m.slot[static_cast<std::size_t>(ja)] = 2;  // axis 2: a's axis, on a's parent (body2)
      m.ode_child[jb] = m.ode_child[static_cast<std::size_t>(ja)] = b.child_body;
      m.ode_parent[jb] = m.ode_parent[static_cast<std::size_t>(ja)] = a.parent_body;
      compound_pairs_.emplace_back(a.name, b.name);
    }
  }
}

// Forward kinematics of the creation posture, the lower sole on z = 0 (or lifted by
// initial_lift); no soles: the root at initial_height.
void Simulation::place_on_ground() {
  const Impl& m = *impl_;
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.linear() = Eigen::AngleAxisd(config_.initial_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  forward_kinematics(robot_, root, m.q0.data(), body_poses_);
  double lowest = 1e9;
  for (int k = 0; k < 2; ++k)
    if (m.foot_body[k] >= 0)
      lowest = std::min(lowest, (body_poses_[static_cast<std::size_t>(m.foot_body[k])] * m.sole_in_body[k]).translation().z());
  root.translation().z() = lowest < 1e9 ? config_.initial_lift - lowest : config_.initial_height;  // no soles: root at initial_height
  forward_kinematics(robot_, root, m.q0.data(), body_poses_);
}

}  // namespace walkreach::sim
