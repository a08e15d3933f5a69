// The firmware model on a synthetic table built with the firmware writer only (no URDF, no
// host tools), so that it also runs on aarch64 under qemu: every joint type (specialized,
// general axis, prismatic, rotated placement) against finite differences and physical
// invariants, and the loader's caches against their definitions.
#include <gtest/gtest.h>

#include <memory>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "tests/model/model_test_util.hpp"
#include "tests/model/synthetic_model.hpp"

namespace walkreach::model::test {
namespace {

const Model& synthetic_model() {
  static const std::unique_ptr<Model> model = [] {
    static std::uint8_t buffer[16384];
    const std::size_t size = build_synthetic_model_table(buffer, sizeof buffer);
    tables::TableView view;
    EXPECT_EQ(view.parse(buffer, size), tables::TableStatus::ok);
    auto m = std::make_unique<Model>();
    EXPECT_EQ(load_model(view, *m), ModelStatus::ok);
    return m;
  }();
  return *model;
}

TEST(ModelFirmware, loader_classifies_joints_and_precomputes_inertias) {
  const Model& m = synthetic_model();
  ASSERT_EQ(m.n_bodies, 5);
  EXPECT_EQ(m.elementary_axis[1], 1);   // revolute_y, identity placement: specialized
  EXPECT_EQ(m.elementary_axis[2], -1);  // tilted axis
  EXPECT_EQ(m.elementary_axis[3], -1);  // prismatic
  EXPECT_EQ(m.elementary_axis[4], -1);  // revolute_z under a rotated placement
  EXPECT_DOUBLE_EQ(m.total_mass, 1 + 2 + 3 + 4 + 5);
  EXPECT_DOUBLE_EQ(m.subtree_mass[0], m.total_mass);
  EXPECT_DOUBLE_EQ(m.subtree_mass[3], 4 + 5);
  for (int i = 0; i < m.n_bodies; ++i) {
    // Parallel axis: I_o = I_c + m (c.c I - c c^T), checked on a direction d: d^T I_o d = d^T I_c d + m |c x d|^2.
    const Vector3 d(0.3, -0.5, 0.8);
    EXPECT_NEAR(d.dot(m.inertia_origin[i] * d), d.dot(m.inertia_com[i] * d) + m.mass[i] * m.com[i].cross(d).squaredNorm(),
                1e-15);
  }
  EXPECT_EQ(find_frame(m, "F"), 5);
  EXPECT_EQ(find_joint(m, "C"), 1);
  EXPECT_EQ(find_frame(m, "nope"), -1);
}

TEST(ModelFirmware, jacobians_match_central_differences_for_every_joint_type) {
  const Model& m = synthetic_model();
  auto data = std::make_unique<Data>(), plus = std::make_unique<Data>(), minus = std::make_unique<Data>();
  std::mt19937_64 rng(31);
  const TangentVector zero = TangentVector::Zero();
  const double h = 1e-5;
  double worst = 0.0, worst_com = 0.0;
  Matrix6x J;
  for (int s = 0; s < 500; ++s) {
    const State st = random_state(m, rng);
    const ConfigVector qp = integrate(m, st.q, st.v, zero, h), qm = integrate(m, st.q, st.v, zero, -h);
    forward_kinematics(m, *plus, qp);
    update_frame_placements(m, *plus);
    forward_kinematics(m, *minus, qm);
    update_frame_placements(m, *minus);
    forward_kinematics(m, *data, st.q);
    for (int f = 0; f < m.n_frames; ++f) {
      Vector6 fd;
      fd.head<3>() = (plus->opf[f] - minus->opf[f]) / (2 * h);
      const Eigen::AngleAxisd turn(Matrix3(plus->oRf[f] * minus->oRf[f].transpose()));
      fd.tail<3>() = turn.axis() * turn.angle() / (2 * h);
      frame_jacobian(m, *data, f, J);
      worst = std::max(worst, relative_error(Vector6(J.leftCols(m.nv) * st.v.head(m.nv)), fd));
    }
    const Vector3 cp = center_of_mass(m, *plus, qp), cm = center_of_mass(m, *minus, qm);
    const Matrix3x& Jc = jacobian_center_of_mass(m, *data, st.q);
    worst_com = std::max(worst_com, relative_error(Vector3(Jc.leftCols(m.nv) * st.v.head(m.nv)), Vector3((cp - cm) / (2 * h))));
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(worst_com, 1e-6);
}

TEST(ModelFirmware, rnea_equals_rate_of_centroidal_momentum_and_gravity_torques_the_com_jacobian) {
  const Model& m = synthetic_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(32);
  const double h = 1e-4;
  double worst = 0.0, worst_g = 0.0, worst_zmp = 0.0;
  for (int s = 0; s < 500; ++s) {
    const State st = random_state(m, rng);
    const Vector6 hp = centroidal_momentum(m, *data, integrate(m, st.q, st.v, st.a, h, 16), velocity_at(st.v, st.a, h));
    const Vector6 hm = centroidal_momentum(m, *data, integrate(m, st.q, st.v, st.a, -h, 16), velocity_at(st.v, st.a, -h));
    const Vector3 com = center_of_mass(m, *data, st.q);
    const TangentVector tau = rnea(m, *data, st.q, st.v, st.a);
    const Matrix3 R = base_rotation(st.q);
    const Vector3 force = R * tau.segment<3>(0);
    Vector6 expected;
    expected.head<3>() = force + m.total_mass * m.gravity;
    expected.tail<3>() = R * tau.segment<3>(3) + (st.q.head<3>() - com).cross(force);
    worst = std::max(worst, relative_error(expected, Vector6((hp - hm) / (2 * h))));
    const TangentVector g = gravity_torques(m, *data, st.q);
    const Matrix3x& Jc = jacobian_center_of_mass(m, *data, st.q);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNv, 1> expected_g =
        -(Jc.leftCols(m.nv).transpose() * (m.total_mass * m.gravity));
    worst_g = std::max(worst_g, relative_error(g.head(m.nv), expected_g));
    Vector3 zmp;
    const TangentVector zero = TangentVector::Zero();
    ASSERT_EQ(multibody_zmp(m, *data, st.q, zero, zero, 0.1, zmp), ModelStatus::ok);
    worst_zmp = std::max(worst_zmp, relative_error(zmp, Vector3(com.x(), com.y(), 0.1)));
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(worst_g, 1e-12);
  EXPECT_LE(worst_zmp, 1e-12);
}

TEST(ModelFirmware, configuration_checks_name_the_problem) {
  const Model& m = synthetic_model();
  ConfigVector q = m.half_sitting;
  EXPECT_EQ(check_configuration(m, q), ModelStatus::ok);
  q[4] = 0.5;  // quaternion no longer unit
  EXPECT_EQ(check_configuration(m, q), ModelStatus::bad_configuration);
  q = m.half_sitting;
  q[8] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_configuration(m, q), ModelStatus::non_finite);
  TangentVector v = TangentVector::Zero();
  EXPECT_EQ(check_tangent(m, v), ModelStatus::ok);
  v[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_tangent(m, v), ModelStatus::non_finite);
  EXPECT_STREQ(name(ModelStatus::no_support), "no_support");
  EXPECT_STREQ(name(ModelSection::body_inertia), "body_inertia");
  EXPECT_STREQ(name(JointType::revolute_y), "revolute_y");
}

}  // namespace
}  // namespace walkreach::model::test
