// KDL (liborocos-kdl + kdl_parser) on the same URDF as the independent reference. The
// floating base is six virtual joints in front of the URDF tree: translations along the
// world x, y, z, then rotations about z, y, x (base orientation Rz(yaw) Ry(pitch) Rx(roll)).
#pragma once

#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/model/model.hpp"
#include "tests/model/hrp2_fixture.hpp"

namespace walkreach::model::test {

inline constexpr const char* kVirtualJoints[6] = {"virtual_tx", "virtual_ty", "virtual_tz",
                                                  "virtual_rz", "virtual_ry", "virtual_rx"};

struct KdlRobot {
  KDL::Tree tree{"world"};
  std::map<std::string, int> q_index;  // joint name -> KDL q index
  int nq = 0;
};

inline std::unique_ptr<KdlRobot> make_kdl_robot_from_model(const urdf::ModelInterfaceSharedPtr& urdf);

inline std::unique_ptr<KdlRobot> make_kdl_robot(const std::string& urdf_path) {
  auto urdf = urdf::parseURDFFile(urdf_path);
  if (!urdf) throw std::runtime_error("urdfdom failed on " + urdf_path);
  return make_kdl_robot_from_model(urdf);
}

inline std::unique_ptr<KdlRobot> make_kdl_robot_from_string(const std::string& xml) {
  auto urdf = urdf::parseURDF(xml);
  if (!urdf) throw std::runtime_error("urdfdom failed on a generated URDF");
  return make_kdl_robot_from_model(urdf);
}

inline std::unique_ptr<KdlRobot> make_kdl_robot_from_model(const urdf::ModelInterfaceSharedPtr& urdf) {
  KDL::Tree body_tree;
  if (!kdl_parser::treeFromUrdfModel(*urdf, body_tree)) throw std::runtime_error("kdl_parser failed");
  auto r = std::make_unique<KdlRobot>();
  const KDL::Joint::JointType types[6] = {KDL::Joint::TransX, KDL::Joint::TransY, KDL::Joint::TransZ,
                                          KDL::Joint::RotZ,   KDL::Joint::RotY,   KDL::Joint::RotX};
  std::string hook = "world";
  const auto root = urdf->getRoot();
  for (int k = 0; k < 6; ++k) {
    KDL::RigidBodyInertia inertia;  // massless virtual links, except the last carries the root link
    std::string name = std::string(kVirtualJoints[k]) + "_link";
    if (k == 5) {
      const auto& in = *root->inertial;
      const auto& o = in.origin;
      const KDL::Rotation R = KDL::Rotation::Quaternion(o.rotation.x, o.rotation.y, o.rotation.z, o.rotation.w);
      // Rotate the inertia about the CoM (RigidBodyInertia with zero mass, as kdl_parser does).
      const KDL::RotationalInertia Ic =
          (R * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(),
                                     KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz)))
              .getRotationalInertia();
      inertia = KDL::RigidBodyInertia(in.mass, KDL::Vector(o.position.x, o.position.y, o.position.z), Ic);
      name = root->name;  // the URDF tree hangs below it
    }
    r->tree.addSegment(KDL::Segment(name, KDL::Joint(kVirtualJoints[k], types[k]), KDL::Frame::Identity(), inertia),
                       hook);
    hook = name;
  }
  r->tree.addTree(body_tree, root->name);
  for (const auto& [name, element] : r->tree.getSegments()) {
    const KDL::Segment& seg = GetTreeElementSegment(element);
    if (seg.getJoint().getType() != KDL::Joint::None) r->q_index[seg.getJoint().getName()] = GetTreeElementQNr(element);
  }
  r->nq = static_cast<int>(r->tree.getNrOfJoints());
  return r;
}

// A base state in KDL's virtual-joint coordinates and the same state in ours.
struct EulerBase {
  double x[3], xd[3], xdd[3];  // world position and its derivatives [m, m/s, m/s^2]
  double e[3], ed[3], edd[3];  // yaw, pitch, roll and their derivatives
};

// Ours from KDL's: R = Rz Ry Rx; w_world = yd ez + pd Rz ey + rd Rz Ry ex; alpha_world its
// derivative; local twist (R^T xd, R^T w); local acceleration (R^T (xdd - w x xd), R^T alpha).
inline void euler_to_local(const EulerBase& b, ConfigVector& q, TangentVector& v, TangentVector& a) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Eigen::Matrix3d Rz = AngleAxisd(b.e[0], Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = AngleAxisd(b.e[1], Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = AngleAxisd(b.e[2], Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R = Rz * Ry * Rx;
  const Vector3d az = Vector3d::UnitZ(), ay = Rz * Vector3d::UnitY(), ax = Rz * Ry * Vector3d::UnitX();
  const Vector3d wz = b.ed[0] * az, wzy = wz + b.ed[1] * ay;
  const Vector3d w = wzy + b.ed[2] * ax;
  const Vector3d alpha = b.edd[0] * az + b.edd[1] * ay + b.ed[1] * wz.cross(ay) + b.edd[2] * ax +
                         b.ed[2] * wzy.cross(ax);
  const Vector3d p(b.x[0], b.x[1], b.x[2]), pd(b.xd[0], b.xd[1], b.xd[2]), pdd(b.xdd[0], b.xdd[1], b.xdd[2]);
  const Eigen::Quaterniond quat(R);
  q.head<3>() = p;
  q[3] = quat.x();
  q[4] = quat.y();
  q[5] = quat.z();
  q[6] = quat.w();
  v.segment<3>(0) = R.transpose() * pd;
  v.segment<3>(3) = R.transpose() * w;
  a.segment<3>(0) = R.transpose() * (pdd - w.cross(pd));
  a.segment<3>(3) = R.transpose() * alpha;
}

inline Eigen::Vector3d to_eigen(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
inline Eigen::Matrix3d to_eigen(const KDL::Rotation& R) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R(r, c);
  return M;
}

// One random state in both coordinate systems.
struct Pair {
  EulerBase base;
  KDL::JntArray q, qd, qdd;
  State ours;
};

inline Pair random_pair(const Model& m, const KdlRobot& kdl, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pair p;
  p.ours = random_state(m, rng);
  for (int k = 0; k < 3; ++k) {
    p.base.x[k] = u(rng);
    p.base.xd[k] = 2 * u(rng);
    p.base.xdd[k] = 10 * u(rng);
    p.base.ed[k] = 2 * u(rng);
    p.base.edd[k] = 10 * u(rng);
  }
  p.base.e[0] = 3.1 * u(rng);
  p.base.e[1] = 1.2 * u(rng);
  p.base.e[2] = 3.1 * u(rng);
  euler_to_local(p.base, p.ours.q, p.ours.v, p.ours.a);
  p.q.resize(kdl.nq);
  p.qd.resize(kdl.nq);
  p.qdd.resize(kdl.nq);
  for (int k = 0; k < 3; ++k) {
    p.q(kdl.q_index.at(kVirtualJoints[k])) = p.base.x[k];
    p.qd(kdl.q_index.at(kVirtualJoints[k])) = p.base.xd[k];
    p.qdd(kdl.q_index.at(kVirtualJoints[k])) = p.base.xdd[k];
    p.q(kdl.q_index.at(kVirtualJoints[3 + k])) = p.base.e[k];
    p.qd(kdl.q_index.at(kVirtualJoints[3 + k])) = p.base.ed[k];
    p.qdd(kdl.q_index.at(kVirtualJoints[3 + k])) = p.base.edd[k];
  }
  for (int j = 0; j < m.n_joints; ++j) {
    const int k = kdl.q_index.at(m.joint_name[j + 1]);
    p.q(k) = p.ours.q[7 + j];
    p.qd(k) = p.ours.v[6 + j];
    p.qdd(k) = p.ours.a[6 + j];
  }
  return p;
}

// KDL's base wrench in our terms: the virtual-joint torques are the projections of the
// force on the world axes and of the moment about the base origin on the rotation axes.
inline Eigen::Matrix<double, 6, 1> base_wrench_as_virtual_torques(const Model& m, const KdlRobot& kdl,
                                                                   const Pair& p, const TangentVector& tau) {
  (void)m;
  KDL::TreeFkSolverPos_recursive fk(kdl.tree);
  const Eigen::Quaterniond quat(p.ours.q[6], p.ours.q[3], p.ours.q[4], p.ours.q[5]);
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  const Eigen::Vector3d force = R * tau.segment<3>(0);
  const Eigen::Vector3d moment = R * tau.segment<3>(3);
  KDL::Frame after_z, after_y;
  fk.JntToCart(p.q, after_z, "virtual_rz_link");
  fk.JntToCart(p.q, after_y, "virtual_ry_link");
  Eigen::Matrix<double, 6, 1> out;
  out.head<3>() = force;
  out[3] = moment.dot(Eigen::Vector3d::UnitZ());
  out[4] = moment.dot(to_eigen(after_z.M) * Eigen::Vector3d::UnitY());
  out[5] = moment.dot(to_eigen(after_y.M) * Eigen::Vector3d::UnitX());
  return out;
}

inline Eigen::Matrix<double, 6, 1> kdl_virtual_torques(const KdlRobot& kdl, const KDL::JntArray& torques) {
  Eigen::Matrix<double, 6, 1> out;
  for (int k = 0; k < 6; ++k) out[k] = torques(kdl.q_index.at(kVirtualJoints[k]));
  return out;
}

}  // namespace walkreach::model::test
