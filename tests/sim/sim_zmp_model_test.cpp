// With flat feet, the ZMP measured in the simulation (ankle F/T, and the contact centre of
// pressure) matches the multibody ZMP of the simulated motion computed by the firmware
// model (firmware/model: floating-base RNEA from the URDF's model table, docs/model.md) —
// an independent implementation of the dynamics in generalized coordinates
// (tests/sim/model_zmp.hpp). Motion: a lateral sway with a squat
// (tests/sim/sim_scenarios.hpp), 1 kHz, the default stepper.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/hrp2.hpp"
#include "tests/sim/model_zmp.hpp"
#include "tests/sim/sim_scenarios.hpp"

namespace walkreach::sim {
namespace {

TEST(SimZmpModel, measured_zmp_matches_firmware_multibody_zmp_while_swaying) {
  SimConfig config = hrp2_config();
  Simulation sim(config);
  testing::ModelZmp reference(config.urdf_path, sim);
  EXPECT_NEAR(reference.model().total_mass, sim.robot_mass(), 1e-9);

  const double h = config.physics_dt;
  std::vector<double> q_ref;
  double sq_ft = 0.0, sq_cop = 0.0, worst = 0.0, sq_lateral = 0.0;
  int n = 0;
  const int steps = static_cast<int>(6.0 / h);
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    if (k % 5 == 0) {
      testing::sway_posture(std::fmax(0.0, t - 1.0), t > 1.0 ? 0.06 : 0.0, 0.5, t > 1.0 ? 0.3 : 0.0, q_ref);
      sim.set_targets(q_ref.data(), 5 * h);
    }
    ASSERT_TRUE(sim.step());
    const SimSensors& s = sim.sensors();
    ASSERT_FALSE(s.fell);
    Eigen::Vector3d zmp;
    ASSERT_TRUE(reference.after_step(s, h, zmp));
    if (t < 0.5) continue;  // first contact settling
    const double e_ft = (s.zmp_measured - zmp.head<2>()).norm();
    sq_ft += e_ft * e_ft;
    sq_cop += (s.cop_contact - zmp.head<2>()).squaredNorm();
    sq_lateral += (s.zmp_measured.y() - s.com.y()) * (s.zmp_measured.y() - s.com.y());
    worst = std::max(worst, e_ft);
    ++n;
  }
  const double rms_ft = std::sqrt(sq_ft / n), rms_cop = std::sqrt(sq_cop / n);
  std::printf("measured (F/T) vs firmware multibody ZMP: rms %.4f mm, max %.4f mm; contact CoP vs multibody rms %.4f mm; "
              "dynamic part |ZMP - CoM|_y rms %.2f mm\n",
              1e3 * rms_ft, 1e3 * worst, 1e3 * rms_cop, 1e3 * std::sqrt(sq_lateral / n));
  EXPECT_LT(rms_ft, 0.005);   // the issue: "within a few mm"; budget 5 mm RMS
  EXPECT_LT(rms_cop, 0.005);
  EXPECT_GT(std::sqrt(sq_lateral / n), 0.001);  // the motion is dynamic: ZMP != CoM projection
}

}  // namespace
}  // namespace walkreach::sim

namespace walkreach::sim {
namespace {

// Compound joints (two co-located hinges as one universal joint, the symmetric middle link
// lumped) change the constraint rows, not the mechanics: the same sway gives the same
// joint trajectories and contact forces as 30 separate hinges.
TEST(SimZmpModel, compound_joints_give_the_same_motion_as_separate_hinges) {
  std::vector<double> q_ref;
  std::vector<std::vector<double>> q[2];
  std::vector<double> fz[2];
  for (int variant = 0; variant < 2; ++variant) {
    SimConfig config = hrp2_config();
    config.compound_joints = variant == 1;
    Simulation sim(config);
    if (variant == 1) {
      EXPECT_EQ(sim.compound_pairs().size(), 8u);
    }
    for (int k = 0; k < 2000; ++k) {
      const double t = k * config.physics_dt;
      if (k % 5 == 0) {
        testing::sway_posture(t, 0.06, 1.0, 0.3, q_ref);
        sim.set_targets(q_ref.data(), 5 * config.physics_dt);
      }
      ASSERT_TRUE(sim.step());
      q[variant].push_back(sim.sensors().q);
      fz[variant].push_back(sim.sensors().contact[0].force.z());
    }
  }
  double dq_max = 0.0, dfz_max = 0.0;
  for (std::size_t k = 0; k < q[0].size(); ++k) {
    for (std::size_t i = 0; i < q[0][k].size(); ++i) dq_max = std::max(dq_max, std::fabs(q[0][k][i] - q[1][k][i]));
    dfz_max = std::max(dfz_max, std::fabs(fz[0][k] - fz[1][k]));
  }
  std::printf("compound vs hinges over 2 s of sway: max |dq| %.2e rad, max |dFz right| %.3f N\n", dq_max, dfz_max);
  EXPECT_LT(dq_max, 1e-4);
  EXPECT_LT(dfz_max, 2.0);
}

}  // namespace
}  // namespace walkreach::sim
