// Closed loop (firmware controller -> hal/sim -> ODE) with scripted servo motions: a squat
// and a weight shift stay upright; during them, with flat feet, the measured ZMP (ankle
// F/T) agrees with the kinematic multibody ZMP; servo torques never exceed their limits,
// also when the knee limit is lowered so that the squat saturates.
#include <gtest/gtest.h>

#include <cstdio>

#include "host/sim/sim_run.hpp"
#include "sim/hrp2.hpp"

namespace walkreach::host {
namespace {

void print(const char* what, const RunResult& r) {
  std::printf("%s: fell %d, zmp vs multibody %.3f mm rms, zmp vs CoM (%.2f, %.2f) mm rms, grf peak %.1f N, "
              "ankle pitch peak %.2f N m, torque/limit max %.4f, saturated steps %llu, heap %llu\n",
              what, r.fell, r.zmp_multibody_rms_mm, r.zmp_error_rms_mm[0], r.zmp_error_rms_mm[1], r.grf_peak_N,
              r.ankle_pitch_torque_peak_Nm, r.torque_limit_ratio_max, static_cast<unsigned long long>(r.torque_saturated_steps),
              static_cast<unsigned long long>(r.heap_allocations));
}

TEST(SimMotion, squat_stays_upright_and_zmp_matches_multibody) {
  RunConfig rc;
  rc.sim = sim::hrp2_config();
  rc.motion = Motion::squat;
  rc.duration_s = 8.0;
  const RunResult r = run_simulation(rc);
  print("squat", r);
  EXPECT_FALSE(r.fell);
  EXPECT_LT(r.zmp_multibody_rms_mm, 5.0);
  EXPECT_LE(r.torque_limit_ratio_max, 1.0 + 1e-9);
  EXPECT_EQ(r.heap_allocations, 0u);
  EXPECT_EQ(r.tick_errors, 0u);
}

TEST(SimMotion, weight_shift_stays_upright_and_zmp_matches_multibody) {
  RunConfig rc;
  rc.sim = sim::hrp2_config();
  rc.motion = Motion::weight_shift;
  rc.duration_s = 9.5;
  const RunResult r = run_simulation(rc);
  print("weight shift", r);
  EXPECT_FALSE(r.fell);
  EXPECT_LT(r.zmp_multibody_rms_mm, 5.0);
  // the weight really went from one foot to the other: the measured ZMP left the middle
  // (feet at y = +-95 mm) by more than 40 mm on each side
  std::printf("measured ZMP y range [%.1f, %.1f] mm\n", r.zmp_measured_y_min_mm, r.zmp_measured_y_max_mm);
  EXPECT_GT(r.zmp_measured_y_max_mm, 40.0);
  EXPECT_LT(r.zmp_measured_y_min_mm, -40.0);
  EXPECT_LE(r.torque_limit_ratio_max, 1.0 + 1e-9);
}

TEST(SimMotion, knee_torque_limit_is_respected_when_saturated) {
  RunConfig rc;
  rc.sim = sim::hrp2_config();
  for (std::size_t i = 0; i < rc.sim.joint_names.size(); ++i)
    if (rc.sim.joint_names[i] == "RLEG_JOINT3" || rc.sim.joint_names[i] == "LLEG_JOINT3")
      rc.sim.servos[i].torque_limit = 40.0;  // [N m] a squat needs more than that
  rc.sim.stop_on_fall = true;
  rc.motion = Motion::squat;
  rc.duration_s = 4.0;
  const RunResult r = run_simulation(rc);
  print("squat, knees limited to 40 N m", r);
  EXPECT_GT(r.torque_saturated_steps, 0u);
  EXPECT_LE(r.torque_limit_ratio_max, 1.0 + 1e-9);
}

}  // namespace
}  // namespace walkreach::host
