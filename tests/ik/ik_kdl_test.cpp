// The IK against KDL (liborocos-kdl + kdl_parser) on the same URDF (docs/ik.md "Tests"):
// the leg chains BODY -> *_SOLE, KDL's forward kinematics and KDL's Newton-Raphson IK with
// joint limits (ChainIkSolverPos_NR_JL); the whole-body solution by KDL's tree FK with the
// floating base as six virtual joints (tests/model/kdl_reference.hpp).
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <cstdio>
#include <random>

#include "tests/ik/ik_fixture.hpp"
#include "tests/model/kdl_reference.hpp"

namespace walkreach::ik::test {
namespace {

const Model& hrp2() { return model::test::hrp2_model(); }

// One leg as KDL sees it: the chain from kdl_parser and the limits read by urdfdom.
struct KdlLeg {
  KDL::Chain chain;
  KDL::JntArray lower, upper;
};

KdlLeg kdl_leg(const char* tip) {
  KdlLeg leg;
  const auto urdf = urdf::parseURDFFile(model::test::hrp2_urdf_path());
  KDL::Tree tree;
  if (!urdf || !kdl_parser::treeFromUrdfModel(*urdf, tree) || !tree.getChain("BODY", tip, leg.chain))
    throw std::runtime_error("kdl leg chain");
  const unsigned n = leg.chain.getNrOfJoints();
  leg.lower.resize(n);
  leg.upper.resize(n);
  unsigned k = 0;
  for (const KDL::Segment& seg : leg.chain.segments) {
    if (seg.getJoint().getType() == KDL::Joint::None) continue;
    const auto joint = urdf->getJoint(seg.getJoint().getName());
    leg.lower(k) = joint->limits->lower;
    leg.upper(k) = joint->limits->upper;
    ++k;
  }
  return leg;
}

Eigen::Vector3d to_eigen(const KDL::Vector& v) { return model::test::to_eigen(v); }
Eigen::Matrix3d to_eigen(const KDL::Rotation& R) { return model::test::to_eigen(R); }

// Random leg angles near half-sitting, 0.02 rad inside the limits.
void random_leg(const Model& m, const LegChain& L, std::mt19937_64& rng, double q[kLegJoints]) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < kLegJoints; ++k) {
    const int j = L.joint[k];
    q[k] = std::clamp(m.half_sitting[7 + j] + 0.35 * u(rng), m.lower_limit[j] + 0.02, m.upper_limit[j] - 0.02);
  }
}

// The closed-form leg against KDL's chain: the sole pose that KDL's FK gives for random
// angles, handed to solve_leg() with the waist at a random pose; KDL's FK of the answer is
// the target, and the answer is the generating angles (the solution is unique within the
// limits).
TEST(IkVsKdl, closed_form_legs_reproduce_kdl_forward_kinematics) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  const char* tips[2] = {"RLEG_SOLE", "LLEG_SOLE"};
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_pose = 0.0, worst_q = 0.0;
  for (int side = 0; side < 2; ++side) {
    const KdlLeg leg = kdl_leg(tips[side]);
    ASSERT_EQ(leg.chain.getNrOfJoints(), static_cast<unsigned>(kLegJoints));
    KDL::ChainFkSolverPos_recursive fk(leg.chain);
    for (int trial = 0; trial < 1000; ++trial) {
      double q_gen[kLegJoints];
      random_leg(m, ik.leg[side], rng, q_gen);
      KDL::JntArray kq(kLegJoints);
      for (int k = 0; k < kLegJoints; ++k) kq(k) = q_gen[k];
      KDL::Frame sole_in_body;
      ASSERT_GE(fk.JntToCart(kq, sole_in_body), 0);
      const Eigen::Vector3d waist_p(u(rng), u(rng), 0.6 + 0.1 * u(rng));
      const Eigen::Matrix3d waist_R = rpy(0.3 * u(rng), 0.3 * u(rng), 3.0 * u(rng));
      const Pose target{waist_p + waist_R * to_eigen(sole_in_body.p), waist_R * to_eigen(sole_in_body.M)};
      double q[kLegJoints];
      ASSERT_TRUE(solve_leg(ik, side, waist_p, waist_R, target, q));
      KDL::JntArray kq_ours(kLegJoints);
      for (int k = 0; k < kLegJoints; ++k) {
        kq_ours(k) = q[k];
        worst_q = std::max(worst_q, std::fabs(q[k] - q_gen[k]));
      }
      KDL::Frame ours;
      ASSERT_GE(fk.JntToCart(kq_ours, ours), 0);
      worst_pose = std::max(worst_pose, (to_eigen(ours.p) - to_eigen(sole_in_body.p)).norm());
      worst_pose = std::max(worst_pose, angle_between(to_eigen(ours.M), to_eigen(sole_in_body.M)));
    }
  }
  std::printf("closed-form legs vs KDL FK: largest sole error %.3g (m, rad), largest angle difference %.3g rad\n",
              worst_pose, worst_q);
  EXPECT_LE(worst_pose, 1e-9);
  EXPECT_LE(worst_q, 1e-9);
}

// KDL's Newton-Raphson IK with joint limits on the same chain and target, seeded 0.1 rad
// away from the generating angles: where it converges, it agrees with the closed form to
// 1e-6 rad.
TEST(IkVsKdl, closed_form_legs_agree_with_kdl_nr_jl) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  const char* tips[2] = {"RLEG_SOLE", "LLEG_SOLE"};
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0, kdl_residual = 0.0;
  int converged = 0, trials = 0;
  for (int side = 0; side < 2; ++side) {
    const KdlLeg leg = kdl_leg(tips[side]);
    KDL::ChainFkSolverPos_recursive fk(leg.chain);
    KDL::ChainIkSolverVel_pinv vel(leg.chain);
    KDL::ChainIkSolverPos_NR_JL nr(leg.chain, leg.lower, leg.upper, fk, vel, 500, 1e-12);
    for (int trial = 0; trial < 500; ++trial, ++trials) {
      double q_gen[kLegJoints];
      random_leg(m, ik.leg[side], rng, q_gen);
      KDL::JntArray kq(kLegJoints), seed(kLegJoints), out(kLegJoints);
      for (int k = 0; k < kLegJoints; ++k) {
        kq(k) = q_gen[k];
        seed(k) = std::clamp(q_gen[k] + 0.1 * u(rng), leg.lower(k), leg.upper(k));
      }
      KDL::Frame target;
      ASSERT_GE(fk.JntToCart(kq, target), 0);
      double q[kLegJoints];
      ASSERT_TRUE(solve_leg(ik, side, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                            Pose{to_eigen(target.p), to_eigen(target.M)}, q));
      if (nr.CartToJnt(seed, target, out) < 0) continue;
      ++converged;
      for (int k = 0; k < kLegJoints; ++k) worst = std::max(worst, std::fabs(out(k) - q[k]));
      KDL::Frame reached;
      ASSERT_GE(fk.JntToCart(out, reached), 0);
      kdl_residual = std::max(kdl_residual, angle_between(to_eigen(reached.M), to_eigen(target.M)));
    }
  }
  // KDL stops on its own twist measure; its answers keep orientation errors of a few 1e-7
  // rad (measured here by the angle of R_target^T R), which is most of the difference.
  std::printf("KDL NR_JL converged on %d of %d leg targets; largest angle difference %.3g rad "
              "(KDL's own orientation residual up to %.3g rad)\n", converged, trials, worst, kdl_residual);
  EXPECT_GE(converged, trials * 9 / 10);
  EXPECT_LE(worst, 1e-6);
}

// The whole-body solution by KDL's tree FK (floating base as virtual joints): soles and
// hands at their targets.
TEST(IkVsKdl, whole_body_solution_meets_the_targets_by_kdl_tree_kinematics) {
  const Model& m = hrp2();
  const IkModel& ik = hrp2_ik();
  const auto kdl = model::test::make_kdl_robot(model::test::hrp2_urdf_path());
  KDL::TreeFkSolverPos_recursive fk(kdl->tree);
  auto d = std::make_unique<IkData>();
  auto g = std::make_unique<Generated>();
  std::mt19937_64 rng(23);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    fill_targets(m, ik, random_near_half_sitting(m, rng), true, *g);
    ConfigVector q;
    ASSERT_EQ(solve(ik, *d, g->targets, m.half_sitting, 0.0, q), IkStatus::ok);
    KDL::JntArray kq(kdl->nq);
    const Eigen::Matrix3d R = model::base_rotation(q);
    const Eigen::Vector3d e = R.eulerAngles(2, 1, 0);  // R = Rz(e0) Ry(e1) Rx(e2)
    for (int k = 0; k < 3; ++k) {
      kq(kdl->q_index.at(model::test::kVirtualJoints[k])) = q[k];
      kq(kdl->q_index.at(model::test::kVirtualJoints[3 + k])) = e[k];
    }
    for (int j = 0; j < m.n_joints; ++j) kq(kdl->q_index.at(m.joint_name[j + 1])) = q[7 + j];
    const Pose* soles[2] = {&g->targets.right_sole, &g->targets.left_sole};
    const Eigen::Vector3d* hands[2] = {&g->targets.right_hand, &g->targets.left_hand};
    for (int s = 0; s < 2; ++s) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(kq, f, m.frame_name[ik.leg[s].sole_frame]), 0);
      worst = std::max(worst, (to_eigen(f.p) - soles[s]->p).norm());
      worst = std::max(worst, angle_between(to_eigen(f.M), soles[s]->R));
      ASSERT_GE(fk.JntToCart(kq, f, m.frame_name[ik.arm[s].hand_frame]), 0);
      worst = std::max(worst, (to_eigen(f.p) - *hands[s]).norm());
    }
  }
  std::printf("whole body by KDL tree FK: largest sole / hand error %.3g (m, rad)\n", worst);
  EXPECT_LE(worst, 1e-6);
}

}  // namespace
}  // namespace walkreach::ik::test
