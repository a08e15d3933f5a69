#include "firmware/control/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace walkreach::control {
namespace {

constexpr int kJoints = 4;

ControllerConfig config() {
  ControllerConfig c;
  c.joint_count = kJoints;
  for (int i = 0; i < kJoints; ++i) {
    c.velocity_limit[i] = 1.0;
    c.position_min[i] = -2.0;
    c.position_max[i] = 2.0;
  }
  return c;
}

hal::SensorFrame sensors_at(double q) {
  hal::SensorFrame s;
  s.joint_count = kJoints;
  s.joint_valid_mask = 0xF;
  for (int i = 0; i < kJoints; ++i) s.q[i] = q;
  return s;
}

TEST(Controller, first_targets_equal_measured_positions) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  const auto s = sensors_at(0.3);
  ASSERT_EQ(c.start(s), Status::ok);
  hal::JointCommand out;
  ASSERT_EQ(c.tick(s, 5000, 5000, out), Status::ok);
  EXPECT_TRUE(out.enable);
  for (int i = 0; i < kJoints; ++i) EXPECT_DOUBLE_EQ(out.q_ref[i], 0.3);
}

TEST(Controller, posture_change_is_minimum_jerk_and_within_velocity_limits) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  const auto s = sensors_at(0.0);
  ASSERT_EQ(c.start(s), Status::ok);
  const double target[kJoints] = {1.0, -1.0, 0.5, 0.0};
  ASSERT_EQ(c.request_posture(target, 0.5), Status::ok);  // too fast for 1 rad/s: stretched
  hal::JointCommand out;
  double previous[kJoints] = {};
  double peak_velocity = 0.0;
  int ticks = 0;
  while (ticks < 2000) {
    EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
    ++ticks;
    for (int i = 0; i < kJoints; ++i) {
      peak_velocity = std::fmax(peak_velocity, std::fabs(out.q_ref[i] - previous[i]) / 0.005);
      previous[i] = out.q_ref[i];
    }
    if (c.telemetry().state == ControllerState::standing) break;
  }
  // duration = 1.875 * 1 rad / 1 rad/s = 1.875 s = 375 ticks; peak velocity is the limit.
  EXPECT_EQ(ticks, 375);
  EXPECT_LE(peak_velocity, 1.0 + 1e-9);
  EXPECT_GT(peak_velocity, 0.99);
  for (int i = 0; i < kJoints; ++i) EXPECT_DOUBLE_EQ(out.q_ref[i], target[i]);
}

TEST(Controller, instant_posture_change_without_velocity_limits_is_applied) {
  ControllerConfig unlimited = config();
  for (int i = 0; i < kJoints; ++i) unlimited.velocity_limit[i] = 0.0;  // 0: unlimited
  Controller c;
  ASSERT_EQ(c.configure(unlimited), Status::ok);
  const auto s = sensors_at(0.0);
  ASSERT_EQ(c.start(s), Status::ok);
  const double target[kJoints] = {0.5, -0.5, 0.25, 0.0};
  ASSERT_EQ(c.request_posture(target, 0.0), Status::ok);
  hal::JointCommand out;
  EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
  for (int i = 0; i < kJoints; ++i) EXPECT_DOUBLE_EQ(out.q_ref[i], target[i]);
  EXPECT_EQ(c.telemetry().state, ControllerState::standing);
}

TEST(Controller, posture_targets_are_clamped_to_joint_limits) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  const auto s = sensors_at(0.0);
  ASSERT_EQ(c.start(s), Status::ok);
  const double target[kJoints] = {5.0, -5.0, 0.0, 0.0};
  ASSERT_EQ(c.request_posture(target, 0.1), Status::ok);
  hal::JointCommand out;
  for (int k = 0; k < 2000; ++k) EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
  EXPECT_DOUBLE_EQ(out.q_ref[0], 2.0);
  EXPECT_DOUBLE_EQ(out.q_ref[1], -2.0);
}

TEST(Controller, bad_posture_requests_leave_the_motion_untouched) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  const auto s = sensors_at(0.1);
  double target[kJoints] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(c.request_posture(target, 1.0), Status::not_ready);  // not started
  ASSERT_EQ(c.start(s), Status::ok);
  target[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.request_posture(target, 1.0), Status::invalid_argument);
  target[2] = 0.0;
  EXPECT_EQ(c.request_posture(target, -1.0), Status::invalid_argument);
  hal::JointCommand out;
  EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
  for (int i = 0; i < kJoints; ++i) EXPECT_DOUBLE_EQ(out.q_ref[i], 0.1);
}

TEST(Controller, goals_are_validated_and_rejections_reported) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  hal::Goal g{2.5, 0.0, 0.2, 1};
  EXPECT_EQ(c.submit_goal(g), GoalVerdict::accepted);
  EXPECT_EQ(c.submit_goal(g), GoalVerdict::stale_sequence);
  hal::Goal nan_goal{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.2, 2};
  EXPECT_EQ(c.submit_goal(nan_goal), GoalVerdict::non_finite);
  EXPECT_EQ(c.submit_goal({50.0, 0.0, 0.2, 3}), GoalVerdict::distance_out_of_range);
  EXPECT_EQ(c.submit_goal({2.0, 3.0, 0.2, 4}), GoalVerdict::lateral_out_of_range);
  EXPECT_EQ(c.submit_goal({2.0, 0.0, -0.1, 5}), GoalVerdict::depth_out_of_range);
  EXPECT_EQ(c.telemetry().rejected_goals, 5u);
  EXPECT_EQ(c.telemetry().last_rejected.sequence, 5);
  EXPECT_DOUBLE_EQ(c.telemetry().goal.drawer_distance_m, 2.5);  // active goal unchanged
}

TEST(Controller, sensor_faults_are_counted_and_command_stays_finite) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  auto s = sensors_at(0.2);
  ASSERT_EQ(c.start(s), Status::ok);
  s.q[1] = std::numeric_limits<double>::quiet_NaN();
  hal::JointCommand out;
  EXPECT_EQ(c.tick(s, 0, 5000, out), Status::invalid_argument);
  EXPECT_EQ(c.telemetry().sensor_faults, 1u);
  for (int i = 0; i < kJoints; ++i) EXPECT_TRUE(std::isfinite(out.q_ref[i]));
}

TEST(Controller, stop_disables_motion_and_holds) {
  Controller c;
  ASSERT_EQ(c.configure(config()), Status::ok);
  const auto s = sensors_at(0.0);
  ASSERT_EQ(c.start(s), Status::ok);
  const double target[kJoints] = {1.0, 1.0, 1.0, 1.0};
  ASSERT_EQ(c.request_posture(target, 2.0), Status::ok);
  hal::JointCommand out;
  for (int k = 0; k < 50; ++k) EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
  const double held = out.q_ref[0];
  c.stop();
  for (int k = 0; k < 50; ++k) EXPECT_EQ(c.tick(s, 0, 5000, out), Status::ok);
  EXPECT_FALSE(out.enable);
  EXPECT_DOUBLE_EQ(out.q_ref[0], held);
  EXPECT_EQ(c.telemetry().state, ControllerState::stopped);
}

TEST(Controller, configure_refuses_bad_configuration) {
  Controller c;
  ControllerConfig bad = config();
  bad.joint_count = capacity::kMaxJoints + 1;
  EXPECT_EQ(c.configure(bad), Status::capacity_exceeded);
  bad = config();
  bad.velocity_limit[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.configure(bad), Status::invalid_argument);
  bad = config();
  bad.position_min[1] = 3.0;
  EXPECT_EQ(c.configure(bad), Status::invalid_argument);
}

}  // namespace
}  // namespace walkreach::control
