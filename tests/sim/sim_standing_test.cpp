// Half-sitting on flat ground, servos holding the posture (docs/sim.md "Tests"):
// 10 s without a fall; static invariants: the vertical contact forces carry the weight
// (sum = m g within 1 %), the measured ZMP sits under the CoM (within 5 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/hrp2.hpp"
#include "sim/simulation.hpp"

namespace walkreach::sim {
namespace {

TEST(SimStanding, half_sitting_10s_no_fall_zmp_under_com_forces_carry_weight) {
  SimConfig config = hrp2_config();
  Simulation sim(config);
  const double mg = sim.robot_mass() * config.gravity;
  double worst_force_error = 0.0, worst_zmp_error = 0.0, worst_cop_error = 0.0;
  const int steps = static_cast<int>(10.0 / config.physics_dt);
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(sim.step());
    const SimSensors& s = sim.sensors();
    ASSERT_FALSE(s.fell) << "fell at t = " << s.time;
    if (s.time < 2.0) continue;  // settling from the initial contact (soles touch at zero load)
    worst_force_error = std::max(worst_force_error, std::fabs(s.vertical_force - mg) / mg);
    worst_zmp_error = std::max(worst_zmp_error, (s.zmp_measured - s.com.head<2>()).norm());
    worst_cop_error = std::max(worst_cop_error, (s.cop_contact - s.com.head<2>()).norm());
    if (k % 1000 == 0)
      std::printf("t %.1f  Fz %.2f N (mg %.2f)  zmp (%.4f %.4f)  cop (%.4f %.4f)  com (%.4f %.4f %.4f) waist %.4f\n", s.time,
                  s.vertical_force, mg, s.zmp_measured.x(), s.zmp_measured.y(), s.cop_contact.x(), s.cop_contact.y(),
                  s.com.x(), s.com.y(), s.com.z(), s.waist_height);
  }
  std::printf("worst: force sum %.4f %%, ZMP-CoM %.3f mm, CoP-CoM %.3f mm\n", 100 * worst_force_error,
              1e3 * worst_zmp_error, 1e3 * worst_cop_error);
  EXPECT_LT(worst_force_error, 0.01);
  EXPECT_LT(worst_zmp_error, 0.005);
  EXPECT_LT(worst_cop_error, 0.005);
}

}  // namespace
}  // namespace walkreach::sim
