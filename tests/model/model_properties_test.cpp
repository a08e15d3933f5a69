// Physical and differential properties of the firmware model, each against an independent
// reference: Jacobians against finite differences of forward kinematics, the RNEA base
// wrench against d/dt of the centroidal momentum (Newton-Euler for the whole robot), the
// gravity torques against the CoM Jacobian (g(q) = -M Jcom^T g), the static multibody ZMP
// against the CoM ground projection.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "tests/model/hrp2_fixture.hpp"

namespace walkreach::model::test {
namespace {


constexpr int kStates = 200;
constexpr double kStep = 1e-5;       // [s] central differences
constexpr double kFdTolerance = 1e-6;  // relative; the difference error is O(h^2)

TEST(ModelProperties, frame_jacobians_match_central_differences_of_forward_kinematics) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(11);
  const TangentVector zero = TangentVector::Zero();
  Matrix6x J;
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const State st = random_state(m, rng);
    const ConfigVector qp = integrate(m, st.q, st.v, zero, kStep), qm = integrate(m, st.q, st.v, zero, -kStep);
    auto plus = std::make_unique<Data>(), minus = std::make_unique<Data>();
    forward_kinematics(m, *plus, qp);
    update_frame_placements(m, *plus);
    forward_kinematics(m, *minus, qm);
    update_frame_placements(m, *minus);
    forward_kinematics(m, *data, st.q);
    for (int f = 0; f < m.n_frames; ++f) {
      Vector6 fd;
      fd.head<3>() = (plus->opf[f] - minus->opf[f]) / (2 * kStep);
      const Eigen::AngleAxisd turn(Matrix3(plus->oRf[f] * minus->oRf[f].transpose()));
      fd.tail<3>() = turn.axis() * turn.angle() / (2 * kStep);
      frame_jacobian(m, *data, f, J);
      const Vector6 twist = J.leftCols(m.nv) * st.v.head(m.nv);
      worst = std::max(worst, relative_error(twist, fd));
    }
  }
  std::printf("frame Jacobians vs central differences: largest relative error %.3g\n", worst);
  EXPECT_LE(worst, kFdTolerance);
}

TEST(ModelProperties, com_jacobian_matches_central_differences_of_com) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(12);
  const TangentVector zero = TangentVector::Zero();
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const State st = random_state(m, rng);
    const Vector3 cp = center_of_mass(m, *data, integrate(m, st.q, st.v, zero, kStep));
    const Vector3 cm = center_of_mass(m, *data, integrate(m, st.q, st.v, zero, -kStep));
    const Matrix3x& J = jacobian_center_of_mass(m, *data, st.q);
    const Vector3 vcom = J.leftCols(m.nv) * st.v.head(m.nv);
    worst = std::max(worst, relative_error(vcom, Vector3((cp - cm) / (2 * kStep))));
  }
  EXPECT_LE(worst, kFdTolerance);
}

TEST(ModelProperties, rnea_base_wrench_equals_rate_of_centroidal_momentum_minus_gravity) {
  // Newton-Euler for the whole robot (Orin & Goswami 2013): the external wrench about the
  // CoM equals d/dt h_G minus the weight; the only external wrench besides gravity is the
  // one RNEA puts on the base.
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(13);
  const double h = 1e-4;  // [s]
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const State st = random_state(m, rng);
    const Vector6 hp = centroidal_momentum(m, *data, integrate(m, st.q, st.v, st.a, h, 16), velocity_at(st.v, st.a, h));
    const Vector6 hm =
        centroidal_momentum(m, *data, integrate(m, st.q, st.v, st.a, -h, 16), velocity_at(st.v, st.a, -h));
    const Vector6 hdot = (hp - hm) / (2 * h);
    const Vector3 com = center_of_mass(m, *data, st.q);
    const TangentVector& tau = rnea(m, *data, st.q, st.v, st.a);
    const Matrix3 R = base_rotation(st.q);
    const Vector3 force = R * tau.segment<3>(0);
    const Vector3 moment_g = R * tau.segment<3>(3) + (st.q.head<3>() - com).cross(force);
    Vector6 expected;
    expected.head<3>() = force + m.total_mass * m.gravity;
    expected.tail<3>() = moment_g;
    worst = std::max(worst, relative_error(expected, hdot));
  }
  std::printf("RNEA vs d/dt centroidal momentum: largest relative error %.3g\n", worst);
  EXPECT_LE(worst, kFdTolerance);
}

TEST(ModelProperties, gravity_torques_equal_minus_weight_through_the_com_jacobian) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(14);
  double worst = 0.0, worst_rnea = 0.0;
  for (int s = 0; s < 1000; ++s) {
    const State st = random_state(m, rng);
    const TangentVector g = gravity_torques(m, *data, st.q);
    const Matrix3x& J = jacobian_center_of_mass(m, *data, st.q);
    const Eigen::VectorXd expected = -(J.leftCols(m.nv).transpose() * (m.total_mass * m.gravity));
    worst = std::max(worst, relative_error(Eigen::VectorXd(g.head(m.nv)), expected));
    const TangentVector zero = TangentVector::Zero();
    const TangentVector full = rnea(m, *data, st.q, zero, zero);
    worst_rnea = std::max(worst_rnea, relative_error(Eigen::VectorXd(g.head(m.nv)), Eigen::VectorXd(full.head(m.nv))));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(worst_rnea, 1e-12);
}

TEST(ModelProperties, zmp_of_a_static_posture_is_the_com_ground_projection) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> ground(-0.5, 0.5);
  const TangentVector zero = TangentVector::Zero();
  double worst = 0.0;
  for (int s = 0; s < 1000; ++s) {
    const State st = random_state(m, rng);
    const double zg = ground(rng);
    Vector3 zmp;
    ContactWrench wrench;
    ASSERT_EQ(multibody_zmp(m, *data, st.q, zero, zero, zg, zmp, &wrench), ModelStatus::ok);
    const Vector3 com = center_of_mass(m, *data, st.q);
    worst = std::max(worst, relative_error(zmp, Vector3(com.x(), com.y(), zg)));
    EXPECT_NEAR(wrench.force.z(), m.total_mass * -m.gravity.z(), 1e-9);
  }
  EXPECT_LE(worst, 1e-12);
  // Half-sitting: the ZMP lies between the soles.
  Vector3 zmp;
  ASSERT_EQ(multibody_zmp(m, *data, m.half_sitting, zero, zero, 0.0, zmp), ModelStatus::ok);
  const Vector3 com = center_of_mass(m, *data, m.half_sitting);
  EXPECT_NEAR(zmp.x(), com.x(), 1e-12);
  EXPECT_NEAR(zmp.y(), com.y(), 1e-12);
}

TEST(ModelProperties, zmp_of_a_free_fall_has_no_support) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  TangentVector v = TangentVector::Zero(), a = TangentVector::Zero();
  a.head<3>() = base_rotation(m.half_sitting).transpose() * m.gravity;  // base falls with g
  Vector3 zmp;
  EXPECT_EQ(multibody_zmp(m, *data, m.half_sitting, v, a, 0.0, zmp), ModelStatus::no_support);
  EXPECT_TRUE(std::isnan(zmp.x()));
}

TEST(ModelProperties, dynamic_zmp_moves_against_the_com_acceleration) {
  // Cart-table (Kajita 2003): with the whole robot translating rigidly at acceleration
  // ax, x_zmp = x_com - (z_com - z_g) ax / g exactly.
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  TangentVector v = TangentVector::Zero(), a = TangentVector::Zero();
  a[0] = 1.5;  // [m/s^2] base frame = world frame in half-sitting
  a[1] = -0.7;
  Vector3 zmp;
  ASSERT_EQ(multibody_zmp(m, *data, m.half_sitting, v, a, 0.0, zmp), ModelStatus::ok);
  const Vector3 com = center_of_mass(m, *data, m.half_sitting);
  const double g = -m.gravity.z();
  EXPECT_NEAR(zmp.x(), com.x() - com.z() * 1.5 / g, 1e-12);
  EXPECT_NEAR(zmp.y(), com.y() + com.z() * 0.7 / g, 1e-12);
}

}  // namespace
}  // namespace walkreach::model::test
