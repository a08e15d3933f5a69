// The general paths of the model (joints about arbitrary axes, prismatic and continuous
// joints, rotated joint placements, massive links on fixed joints merged into their body,
// frames on fixed chains) against KDL on random URDF trees: forward kinematics of every
// frame, frame Jacobians and floating-base inverse dynamics. HRP-2 exercises only the
// axis-specialized path; these trees exercise the rest.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "firmware/model/kinematics.hpp"
#include "firmware/model/rnea.hpp"
#include "host/model/urdf_model.hpp"
#include "tests/model/kdl_reference.hpp"

namespace walkreach::model::test {
namespace {

// A random tree: `movable` joints (revolute about random or coordinate axes, continuous,
// prismatic), plus fixed links, some massive, some massless frames.
std::string random_urdf(std::mt19937_64& rng, int movable) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.5, 2.0);
  std::ostringstream x;
  x.precision(17);
  auto inertial = [&](std::ostringstream& o) {
    // A random positive-definite inertia: a box's, rotated by a random rpy.
    const double m = pos(rng), a = 0.1 * pos(rng), b = 0.1 * pos(rng), c = 0.1 * pos(rng);
    o << "<inertial><origin xyz=\"" << 0.1 * u(rng) << " " << 0.1 * u(rng) << " " << 0.1 * u(rng) << "\" rpy=\""
      << u(rng) << " " << u(rng) << " " << u(rng) << "\"/><mass value=\"" << m << "\"/><inertia ixx=\""
      << m / 12 * (b * b + c * c) << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << m / 12 * (a * a + c * c)
      << "\" iyz=\"0\" izz=\"" << m / 12 * (a * a + b * b) << "\"/></inertial>";
  };
  x << "<robot name=\"random\">\n<link name=\"L0\">";
  inertial(x);
  x << "</link>\n";
  std::vector<bool> massless{false};
  int links = 1, moving = 0;
  while (moving < movable) {
    const int parent = std::uniform_int_distribution<int>(0, links - 1)(rng);
    if (massless[parent] && u(rng) < 0.5) continue;
    const int kind = std::uniform_int_distribution<int>(0, 9)(rng);
    const std::string name = "L" + std::to_string(links);
    const bool fixed = kind >= 8;
    const bool has_mass = !fixed || kind == 8;
    x << "<link name=\"" << name << "\">";
    if (has_mass) inertial(x);
    x << "</link>\n<joint name=\"J" << links << "\" type=\"";
    x << (fixed ? "fixed" : kind == 6 ? "prismatic" : kind == 7 ? "continuous" : "revolute") << "\">";
    x << "<parent link=\"L" << parent << "\"/><child link=\"" << name << "\"/>";
    const bool rotated = kind % 2 == 0;
    x << "<origin xyz=\"" << 0.3 * u(rng) << " " << 0.3 * u(rng) << " " << 0.3 * u(rng) << "\" rpy=\""
      << (rotated ? u(rng) : 0.0) << " " << (rotated ? u(rng) : 0.0) << " " << (rotated ? u(rng) : 0.0) << "\"/>";
    if (!fixed) {
      if (kind < 3)
        x << "<axis xyz=\"" << (kind == 0) << " " << (kind == 1) << " " << (kind == 2) << "\"/>";
      else
        x << "<axis xyz=\"" << u(rng) << " " << u(rng) << " " << u(rng) << "\"/>";
      x << "<limit lower=\"" << (kind == 6 ? -0.3 : -2.5) << "\" upper=\"" << (kind == 6 ? 0.3 : 2.5)
        << "\" velocity=\"3\" effort=\"100\"/>";
      ++moving;
    }
    x << "</joint>\n";
    massless.push_back(!has_mass);
    ++links;
  }
  x << "</robot>\n";
  return x.str();
}

TEST(ModelRandomTrees, fk_jacobians_and_rnea_match_kdl_on_random_trees_and_states) {
  std::mt19937_64 rng(21);
  double worst_fk = 0.0, worst_jac = 0.0, worst_tau = 0.0, worst_base = 0.0;
  int general = 0, prismatic = 0, merged_frames = 0;
  constexpr int kTrees = 10, kStatesPerTree = 100;  // 1000 states in all
  for (int t = 0; t < kTrees; ++t) {
    const std::string xml = random_urdf(rng, 14);
    const host::RobotDescription robot = host::parse_urdf_string(xml, "random.urdf");
    const std::unique_ptr<Model> model = host::load_model_image(host::build_model_table(robot), "random");
    const Model& m = *model;
    for (int i = 1; i < m.n_bodies; ++i) {
      general += m.elementary_axis[i] < 0;
      prismatic += m.joint_type[i] == JointType::prismatic;
    }
    merged_frames += m.n_frames - m.n_bodies;
    const auto kdl = make_kdl_robot_from_string(xml);
    KDL::TreeFkSolverPos_recursive fk(kdl->tree);
    KDL::TreeJntToJacSolver jac(kdl->tree);
    KDL::TreeIdSolver_RNE id(kdl->tree, KDL::Vector(m.gravity.x(), m.gravity.y(), m.gravity.z()));
    KDL::JntArray torques(kdl->nq);
    KDL::Jacobian ref_jac(kdl->nq);
    auto data = std::make_unique<Data>();
    Matrix6x J;
    for (int s = 0; s < kStatesPerTree; ++s) {
      const Pair p = random_pair(m, *kdl, rng);
      forward_kinematics(m, *data, p.ours.q);
      update_frame_placements(m, *data);
      for (int f = 0; f < m.n_frames; ++f) {
        KDL::Frame X;
        ASSERT_GE(fk.JntToCart(p.q, X, m.frame_name[f]), 0);
        worst_fk = std::max(worst_fk, relative_error(data->opf[f], to_eigen(X.p)));
        worst_fk = std::max(worst_fk, relative_error(data->oRf[f], to_eigen(X.M)));
        frame_jacobian(m, *data, f, J);
        ASSERT_GE(jac.JntToJac(p.q, ref_jac, m.frame_name[f]), 0);
        Eigen::MatrixXd ours(6, m.n_joints), theirs(6, m.n_joints);
        for (int j = 0; j < m.n_joints; ++j) {
          ours.col(j) = J.col(6 + j);
          theirs.col(j) = ref_jac.data.col(kdl->q_index.at(m.joint_name[j + 1]));
        }
        worst_jac = std::max(worst_jac, relative_error(ours, theirs));
      }
      KDL::WrenchMap none;
      ASSERT_GE(id.CartToJnt(p.q, p.qd, p.qdd, none, torques), 0);
      const TangentVector& tau = rnea(m, *data, p.ours.q, p.ours.v, p.ours.a);
      Eigen::VectorXd ours(m.n_joints), theirs(m.n_joints);
      for (int j = 0; j < m.n_joints; ++j) {
        ours[j] = tau[6 + j];
        theirs[j] = torques(kdl->q_index.at(m.joint_name[j + 1]));
      }
      worst_tau = std::max(worst_tau, relative_error(ours, theirs));
      worst_base = std::max(worst_base, relative_error(base_wrench_as_virtual_torques(m, *kdl, p, tau),
                                                       kdl_virtual_torques(*kdl, torques)));
    }
  }
  std::printf("random trees: %d general joints, %d prismatic, %d fixed-link frames; largest relative error "
              "vs KDL: FK %.3g, Jacobians %.3g, joint torques %.3g, base wrench %.3g\n",
              general, prismatic, merged_frames, worst_fk, worst_jac, worst_tau, worst_base);
  EXPECT_GT(general, 0);
  EXPECT_GT(prismatic, 0);
  EXPECT_GT(merged_frames, 0);
  EXPECT_LE(worst_fk, 1e-9);
  EXPECT_LE(worst_jac, 1e-9);
  EXPECT_LE(worst_tau, 1e-9);
  EXPECT_LE(worst_base, 1e-9);
}

}  // namespace
}  // namespace walkreach::model::test
