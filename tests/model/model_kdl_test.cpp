// FK, frame Jacobians, CoM, CoM Jacobian and floating-base inverse dynamics of the firmware
// model against KDL (TreeFkSolverPos_recursive, TreeJntToJacSolver, TreeIdSolver_RNE) on
// the same URDF, 1000 random states each; the floating base is six virtual joints in KDL.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/rnea.hpp"
#include "tests/model/hrp2_fixture.hpp"
#include "tests/model/kdl_reference.hpp"

namespace walkreach::model::test {
namespace {

constexpr int kStates = 1000;
constexpr double kTolerance = 1e-9;  // ||ours - KDL||_inf / max(||KDL||_inf, 1) (docs/model.md "5. Tests")

class ModelVsKdl : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { kdl_ = make_kdl_robot(hrp2_urdf_path()).release(); }
  static void TearDownTestSuite() {
    delete kdl_;
    kdl_ = nullptr;
  }

  Pair random_pair(std::mt19937_64& rng) const { return test::random_pair(hrp2_model(), *kdl_, rng); }

  static KdlRobot* kdl_;
};
KdlRobot* ModelVsKdl::kdl_ = nullptr;

TEST_F(ModelVsKdl, forward_kinematics_of_all_frames_matches_kdl_on_random_states) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  KDL::TreeFkSolverPos_recursive fk(kdl_->tree);
  std::mt19937_64 rng(1);
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Pair p = random_pair(rng);
    forward_kinematics(m, *data, p.ours.q);
    update_frame_placements(m, *data);
    for (int f = 0; f < m.n_frames; ++f) {
      KDL::Frame ref;
      ASSERT_GE(fk.JntToCart(p.q, ref, m.frame_name[f]), 0) << m.frame_name[f];
      worst = std::max(worst, relative_error(data->opf[f], to_eigen(ref.p)));
      worst = std::max(worst, relative_error(data->oRf[f], to_eigen(ref.M)));
    }
  }
  std::printf("FK: largest relative error vs KDL over %d states x %d frames: %.3g\n", kStates, m.n_frames, worst);
  RecordProperty("largest_relative_error", std::to_string(worst));
  EXPECT_LE(worst, kTolerance);
}

TEST_F(ModelVsKdl, frame_jacobians_match_kdl_on_random_states) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  KDL::TreeJntToJacSolver jac(kdl_->tree);
  KDL::Jacobian ref(kdl_->nq);
  Matrix6x J;
  std::mt19937_64 rng(2);
  double worst = 0.0;
  const char* frames[] = {"RLEG_SOLE", "LLEG_SOLE", "RARM_HAND", "LARM_HAND", "CHEST_IMU", "HEAD_LINK1",
                          "RLEG_FORCE_SENSOR", "BODY"};
  for (int s = 0; s < kStates; ++s) {
    const Pair p = random_pair(rng);
    forward_kinematics(m, *data, p.ours.q);
    for (const char* name : frames) {
      const int f = find_frame(m, name);
      ASSERT_GE(f, 0) << name;
      frame_jacobian(m, *data, f, J);
      ASSERT_GE(jac.JntToJac(p.q, ref, name), 0) << name;
      // Joint columns must be equal.
      Eigen::Matrix<double, 6, Eigen::Dynamic> ours(6, m.n_joints), theirs(6, m.n_joints);
      for (int j = 0; j < m.n_joints; ++j) {
        ours.col(j) = J.col(6 + j);
        theirs.col(j) = ref.data.col(kdl_->q_index.at(m.joint_name[j + 1]));
      }
      worst = std::max(worst, relative_error(ours, theirs));
      // Base columns: the same frame twist from our local base twist and from the virtual-joint rates.
      Vector6 twist_ours = J.leftCols<6>() * p.ours.v.head<6>();
      Vector6 twist_kdl = Vector6::Zero();
      for (int k = 0; k < 6; ++k) twist_kdl += ref.data.col(kdl_->q_index.at(kVirtualJoints[k])) * p.qd(kdl_->q_index.at(kVirtualJoints[k]));
      worst = std::max(worst, relative_error(twist_ours, twist_kdl));
    }
  }
  std::printf("Jacobians: largest relative error vs KDL: %.3g\n", worst);
  EXPECT_LE(worst, kTolerance);
}

TEST_F(ModelVsKdl, floating_base_rnea_matches_kdl_on_random_states) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  KDL::TreeIdSolver_RNE id(kdl_->tree, KDL::Vector(m.gravity.x(), m.gravity.y(), m.gravity.z()));
  KDL::TreeFkSolverPos_recursive fk(kdl_->tree);
  KDL::JntArray torques(kdl_->nq);
  KDL::WrenchMap no_external;
  std::mt19937_64 rng(3);
  double worst_joint = 0.0, worst_base = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Pair p = random_pair(rng);
    ASSERT_GE(id.CartToJnt(p.q, p.qd, p.qdd, no_external, torques), 0);
    const TangentVector& tau = rnea(m, *data, p.ours.q, p.ours.v, p.ours.a);
    Eigen::VectorXd ours(m.n_joints), theirs(m.n_joints);
    for (int j = 0; j < m.n_joints; ++j) {
      ours[j] = tau[6 + j];
      theirs[j] = torques(kdl_->q_index.at(m.joint_name[j + 1]));
    }
    worst_joint = std::max(worst_joint, relative_error(ours, theirs));
    // Base wrench: KDL's virtual-joint torques are its projections on the virtual axes, the
    // force on the world axes, the moment about the base origin on the rotation axes.
    const Matrix3 R = base_rotation(p.ours.q);
    const Vector3 force = R * tau.segment<3>(0);
    const Vector3 moment = R * tau.segment<3>(3);
    Eigen::Matrix<double, 6, 1> base_ours, base_kdl;
    for (int k = 0; k < 3; ++k) {
      base_ours[k] = force[k];
      base_kdl[k] = torques(kdl_->q_index.at(kVirtualJoints[k]));
    }
    KDL::Frame after_z, after_y;
    fk.JntToCart(p.q, after_z, "virtual_rz_link");
    fk.JntToCart(p.q, after_y, "virtual_ry_link");
    base_ours[3] = moment.dot(Vector3::UnitZ());
    base_ours[4] = moment.dot(to_eigen(after_z.M) * Vector3::UnitY());
    base_ours[5] = moment.dot(to_eigen(after_y.M) * Vector3::UnitX());
    for (int k = 3; k < 6; ++k) base_kdl[k] = torques(kdl_->q_index.at(kVirtualJoints[k]));
    worst_base = std::max(worst_base, relative_error(base_ours, base_kdl));
  }
  std::printf("RNEA: largest relative error vs KDL: joints %.3g, base wrench %.3g\n", worst_joint, worst_base);
  EXPECT_LE(worst_joint, kTolerance);
  EXPECT_LE(worst_base, kTolerance);
}

TEST_F(ModelVsKdl, com_and_com_jacobian_match_kdl_segment_sums_on_random_states) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  KDL::TreeFkSolverPos_recursive fk(kdl_->tree);
  KDL::TreeJntToJacSolver jac(kdl_->tree);
  KDL::Jacobian seg_jac(kdl_->nq);
  std::mt19937_64 rng(4);
  double worst_com = 0.0, worst_jac = 0.0;
  for (int s = 0; s < kStates / 5; ++s) {  // one KDL Jacobian per segment: 200 states
    const Pair p = random_pair(rng);
    jacobian_center_of_mass(m, *data, p.ours.q);
    Vector3 com = Vector3::Zero();
    double mass = 0.0;
    Eigen::MatrixXd Jcom = Eigen::MatrixXd::Zero(3, kdl_->nq);
    for (const auto& [name, element] : kdl_->tree.getSegments()) {
      const KDL::RigidBodyInertia& I = GetTreeElementSegment(element).getInertia();
      if (I.getMass() <= 0.0) continue;
      KDL::Frame X;
      fk.JntToCart(p.q, X, name);
      const KDL::Vector c = X * I.getCOG();
      com += I.getMass() * to_eigen(c);
      mass += I.getMass();
      jac.JntToJac(p.q, seg_jac, name);
      seg_jac.changeRefPoint(c - X.p);
      Jcom += I.getMass() * seg_jac.data.topRows<3>();
    }
    com /= mass;
    Jcom /= mass;
    worst_com = std::max(worst_com, relative_error(data->com, com));
    Eigen::MatrixXd ours(3, m.n_joints), theirs(3, m.n_joints);
    for (int j = 0; j < m.n_joints; ++j) {
      ours.col(j) = data->Jcom.col(6 + j);
      theirs.col(j) = Jcom.col(kdl_->q_index.at(m.joint_name[j + 1]));
    }
    worst_jac = std::max(worst_jac, relative_error(ours, theirs));
    EXPECT_NEAR(mass, m.total_mass, 1e-12);
  }
  std::printf("CoM: largest relative error vs KDL: CoM %.3g, CoM Jacobian %.3g\n", worst_com, worst_jac);
  EXPECT_LE(worst_com, kTolerance);
  EXPECT_LE(worst_jac, kTolerance);
}

}  // namespace
}  // namespace walkreach::model::test
