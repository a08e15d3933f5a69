#include "hal/mock/mock_hal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace walkreach::hal {
namespace {

MockConfig config3() {
  MockConfig c;
  c.joint_count = 3;
  c.initial_q[0] = 0.1;
  c.initial_q[1] = -0.2;
  c.initial_q[2] = 0.3;
  for (int i = 0; i < 3; ++i) c.velocity_limit[i] = 1.0;
  return c;
}

TEST(MockHal, lifecycle_allows_only_legal_transitions) {
  MockHal hal(config3());
  std::uint64_t now = 0;
  SensorFrame s;
  JointCommand cmd;
  cmd.joint_count = 3;
  EXPECT_EQ(hal.lifecycle(), Lifecycle::unconfigured);
  EXPECT_EQ(hal.read(0, 5000, s), HalStatus::wrong_state);
  EXPECT_EQ(hal.wait_next_tick(now), HalStatus::wrong_state);
  EXPECT_EQ(hal.activate(), HalStatus::wrong_state);
  EXPECT_EQ(hal.configure(), HalStatus::ok);
  EXPECT_EQ(hal.configure(), HalStatus::wrong_state);
  EXPECT_EQ(hal.read(0, 5000, s), HalStatus::ok);  // states readable when inactive
  EXPECT_EQ(hal.write(0, 5000, cmd), HalStatus::wrong_state);  // motion not allowed yet
  EXPECT_EQ(hal.deactivate(), HalStatus::wrong_state);
  EXPECT_EQ(hal.activate(), HalStatus::ok);
  EXPECT_EQ(hal.lifecycle(), Lifecycle::active);
  EXPECT_EQ(hal.deactivate(), HalStatus::ok);
  EXPECT_EQ(hal.lifecycle(), Lifecycle::inactive);
}

TEST(MockHal, activation_seeds_targets_from_measured_positions) {
  MockHal hal(config3());
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  ASSERT_EQ(hal.activate(), HalStatus::ok);
  EXPECT_DOUBLE_EQ(hal.targets()[0], 0.1);
  EXPECT_DOUBLE_EQ(hal.targets()[1], -0.2);
  EXPECT_DOUBLE_EQ(hal.targets()[2], 0.3);
}

TEST(MockHal, lockstep_time_advances_one_period_per_tick) {
  MockHal hal(config3());
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  std::uint64_t now = 0;
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(hal.wait_next_tick(now), HalStatus::ok);
    EXPECT_EQ(now, 5000u * static_cast<std::uint64_t>(k));
  }
}

// The servo model is a first-order lag with a velocity limit: compare with its analytic
// step response while unsaturated, and with the limit while saturated.
TEST(MockHal, servo_follows_first_order_lag_and_respects_velocity_limit) {
  MockConfig c = config3();
  c.velocity_limit[0] = 100.0;  // joint 0 unsaturated
  c.velocity_limit[1] = 0.5;    // joint 1 saturated
  MockHal hal(c);
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  ASSERT_EQ(hal.activate(), HalStatus::ok);
  std::uint64_t now = 0;
  SensorFrame s;
  ASSERT_EQ(hal.wait_next_tick(now), HalStatus::ok);
  ASSERT_EQ(hal.read(now, 5000, s), HalStatus::ok);
  JointCommand cmd;
  cmd.joint_count = 3;
  cmd.enable = true;
  cmd.q_ref[0] = 0.2;   // step of 0.1
  cmd.q_ref[1] = 0.8;   // step of 1.0
  cmd.q_ref[2] = 0.3;
  ASSERT_EQ(hal.write(now, 5000, cmd), HalStatus::ok);
  const std::uint64_t t0 = now;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(hal.wait_next_tick(now), HalStatus::ok);
    ASSERT_EQ(hal.read(now, 5000, s), HalStatus::ok);
    const double t = static_cast<double>(now - t0) * 1e-6;
    EXPECT_NEAR(s.q[0], 0.2 - 0.1 * std::exp(-t / c.servo_time_constant_s), 1e-12);
    EXPECT_LE(std::fabs(s.dq[1]), 0.5 + 1e-12);
    EXPECT_NEAR(s.q[1], -0.2 + 0.5 * t, 1e-12);
  }
}

TEST(MockHal, non_finite_command_is_rejected_and_nothing_is_applied) {
  MockHal hal(config3());
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  ASSERT_EQ(hal.activate(), HalStatus::ok);
  JointCommand cmd;
  cmd.joint_count = 3;
  cmd.enable = true;
  cmd.q_ref[0] = 1.0;
  cmd.q_ref[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(hal.write(0, 5000, cmd), HalStatus::invalid_command);
  EXPECT_DOUBLE_EQ(hal.targets()[0], 0.1);
  cmd.q_ref[1] = 0.0;
  cmd.joint_count = 2;
  EXPECT_EQ(hal.write(0, 5000, cmd), HalStatus::invalid_command);
}

TEST(MockHal, reports_weight_on_the_feet_and_upright_imu) {
  MockConfig c = config3();
  c.robot_mass_kg = 58.0;
  MockHal hal(c);
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  SensorFrame s;
  ASSERT_EQ(hal.read(0, 5000, s), HalStatus::ok);
  EXPECT_NEAR(s.foot_wrench[0].force[2] + s.foot_wrench[1].force[2], 58.0 * 9.81, 1e-9);
  EXPECT_DOUBLE_EQ(s.imu.orientation_wxyz[0], 1.0);
  EXPECT_DOUBLE_EQ(s.imu.linear_acceleration[2], 9.81);
  EXPECT_EQ(s.joint_valid_mask, 0x7u);
}

TEST(MockHal, goal_queue_is_fifo_and_bounded) {
  MockHal hal(config3());
  Goal g;
  for (int i = 0; i < 8; ++i) {
    g.sequence = static_cast<std::uint16_t>(i);
    EXPECT_TRUE(hal.push_goal(g));
  }
  EXPECT_FALSE(hal.push_goal(g));
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(hal.poll_goal(g));
    EXPECT_EQ(g.sequence, i);
  }
  EXPECT_FALSE(hal.poll_goal(g));
}

TEST(MockHal, real_time_mode_keeps_the_period) {
  MockConfig c = config3();
  c.real_time = true;
  MockHal hal(c);
  ASSERT_EQ(hal.configure(), HalStatus::ok);
  std::uint64_t now = 0;
  timespec a{}, b{};
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (int k = 0; k < 20; ++k) {
    const HalStatus waited = hal.wait_next_tick(now);  // a loaded machine may run a tick late
    EXPECT_TRUE(waited == HalStatus::ok || waited == HalStatus::deadline_missed) << name(waited);
  }
  clock_gettime(CLOCK_MONOTONIC, &b);
  const double elapsed = static_cast<double>(b.tv_sec - a.tv_sec) + 1e-9 * static_cast<double>(b.tv_nsec - a.tv_nsec);
  EXPECT_GE(elapsed, 0.095);  // 20 absolute 5 ms deadlines cannot pass sooner than 100 ms
  EXPECT_EQ(now, 100000u);
}

}  // namespace
}  // namespace walkreach::hal
