// Fall detection (waist height, trunk tilt) through the HAL: fires on a hard push, stops
// the simulation and the HAL reports `stopped`; does not fire while the robot stands.
#include <gtest/gtest.h>

#include "firmware/model/hrp2_robot.hpp"
#include "hal/sim/sim_hal.hpp"
#include "sim/hrp2.hpp"

namespace walkreach {
namespace {

// Holds half-sitting through the HAL for `seconds`; pushes at 1 s if `push_N` > 0.
// Returns the number of ticks run before the HAL stopped.
int run(double seconds, double push_N, bool& fell, hal::HalStatus& last) {
  sim::Simulation simulation(sim::hrp2_config());
  hal::SimHal backend(simulation);
  EXPECT_EQ(backend.configure(), hal::HalStatus::ok);
  static hal::SensorFrame sensors;
  static hal::JointCommand command;
  std::uint64_t now = 0;
  EXPECT_EQ(backend.wait_next_tick(now), hal::HalStatus::ok);
  EXPECT_EQ(backend.read(now, 5000, sensors), hal::HalStatus::ok);
  EXPECT_EQ(backend.activate(), hal::HalStatus::ok);
  command.joint_count = backend.joint_count();
  command.enable = true;
  for (int i = 0; i < command.joint_count; ++i) command.q_ref[i] = model::kHrp2HalfSitting[i];
  int ticks = 0;
  last = hal::HalStatus::ok;
  const int total = static_cast<int>(seconds / 0.005);
  for (; ticks < total; ++ticks) {
    last = backend.wait_next_tick(now);
    if (last == hal::HalStatus::stopped) break;
    if (push_N > 0.0 && ticks == 200) simulation.push(Eigen::Vector3d(push_N, 0, 0), 0.2);
    // the targets really reach the servos: a failing write would leave the robot on its
    // activation targets and make "standing does not fall" vacuous
    EXPECT_EQ(backend.read(now, 5000, sensors), hal::HalStatus::ok);
    EXPECT_EQ(backend.write(now, 5000, command), hal::HalStatus::ok);
  }
  fell = simulation.sensors().fell;
  return ticks;
}

TEST(SimFall, standing_does_not_trigger_fall_detection) {
  bool fell = true;
  hal::HalStatus last;
  const int ticks = run(4.0, 0.0, fell, last);
  EXPECT_FALSE(fell);
  EXPECT_EQ(ticks, 800);
  EXPECT_EQ(last, hal::HalStatus::ok);
}

TEST(SimFall, hard_push_triggers_fall_detection_and_stops) {
  bool fell = false;
  hal::HalStatus last;
  const int ticks = run(6.0, 600.0, fell, last);  // 600 N for 0.2 s at the waist: 120 N s
  EXPECT_TRUE(fell);
  EXPECT_EQ(last, hal::HalStatus::stopped);
  EXPECT_LT(ticks, 1200);
  EXPECT_GT(ticks, 200);
}

TEST(SimFall, small_push_is_survived) {
  bool fell = true;
  hal::HalStatus last;
  run(4.0, 60.0, fell, last);  // 12 N s
  EXPECT_FALSE(fell);
}

}  // namespace
}  // namespace walkreach
