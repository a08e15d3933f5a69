// The simulation backend keeps the HAL contract (hal/hal.hpp): lifecycle, typed returns,
// lockstep time, sensor frames from the simulation, targets applied only while active.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/model/hrp2_robot.hpp"
#include "hal/sim/sim_hal.hpp"
#include "sim/hrp2.hpp"

namespace walkreach {
namespace {

TEST(SimHal, lifecycle_lockstep_time_and_sensor_frames) {
  sim::Simulation simulation(sim::hrp2_config());
  hal::SimHal backend(simulation);
  static hal::SensorFrame frame;
  static hal::JointCommand command;
  std::uint64_t now = 0;
  EXPECT_EQ(backend.wait_next_tick(now), hal::HalStatus::wrong_state);
  EXPECT_EQ(backend.read(0, 5000, frame), hal::HalStatus::wrong_state);
  ASSERT_EQ(backend.configure(), hal::HalStatus::ok);
  EXPECT_EQ(backend.configure(), hal::HalStatus::wrong_state);
  EXPECT_EQ(backend.lifecycle(), hal::Lifecycle::inactive);
  EXPECT_EQ(backend.joint_count(), model::kHrp2JointCount);
  EXPECT_STREQ(backend.backend_name(), "sim");
  EXPECT_EQ(backend.steps_per_tick(), 5);

  command.joint_count = backend.joint_count();
  command.enable = true;
  for (int i = 0; i < command.joint_count; ++i) command.q_ref[i] = model::kHrp2HalfSitting[i];
  EXPECT_EQ(backend.write(0, 5000, command), hal::HalStatus::wrong_state);  // not active yet

  ASSERT_EQ(backend.wait_next_tick(now), hal::HalStatus::ok);
  EXPECT_EQ(now, 5000u);  // simulation time, one period per call
  EXPECT_NEAR(simulation.time(), 0.005, 1e-12);
  ASSERT_EQ(backend.read(now, 5000, frame), hal::HalStatus::ok);
  EXPECT_EQ(frame.stamp_us, 5000u);
  EXPECT_EQ(frame.joint_count, model::kHrp2JointCount);
  EXPECT_EQ(frame.joint_valid_mask, (1u << model::kHrp2JointCount) - 1u);
  for (int i = 0; i < frame.joint_count; ++i) EXPECT_NEAR(frame.q[i], model::kHrp2HalfSitting[i], 0.02);

  ASSERT_EQ(backend.activate(), hal::HalStatus::ok);
  command.q_ref[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(backend.write(now, 5000, command), hal::HalStatus::invalid_command);
  command.q_ref[3] = model::kHrp2HalfSitting[3];
  command.joint_count = 12;
  EXPECT_EQ(backend.write(now, 5000, command), hal::HalStatus::invalid_command);
  command.joint_count = model::kHrp2JointCount;
  ASSERT_EQ(backend.write(now, 5000, command), hal::HalStatus::ok);

  for (int k = 0; k < 400; ++k) {  // 2 s
    ASSERT_EQ(backend.wait_next_tick(now), hal::HalStatus::ok);
    ASSERT_EQ(backend.read(now, 5000, frame), hal::HalStatus::ok);
    ASSERT_EQ(backend.write(now, 5000, command), hal::HalStatus::ok);
  }
  EXPECT_EQ(now, 401u * 5000u);
  // standing: the F/T sensors plus the weight below them carry the robot, the IMU feels +g
  // upwards with the trunk upright and still
  const double mg = simulation.robot_mass() * 9.81;
  const double ft_sum = frame.foot_wrench[0].force[2] + frame.foot_wrench[1].force[2];
  EXPECT_GT(ft_sum, 0.9 * mg);
  EXPECT_LT(ft_sum, mg);
  EXPECT_NEAR(frame.imu.linear_acceleration[2], 9.81, 0.05);
  EXPECT_NEAR(frame.imu.orientation_wxyz[0], 1.0, 1e-3);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(frame.imu.angular_velocity[a], 0.0, 1e-3);

  hal::Goal goal{2.0, 0.1, 0.2, 7};
  EXPECT_TRUE(backend.push_goal(goal));
  hal::Goal got;
  EXPECT_TRUE(backend.poll_goal(got));
  EXPECT_EQ(got.sequence, 7);
  EXPECT_FALSE(backend.poll_goal(got));

  ASSERT_EQ(backend.deactivate(), hal::HalStatus::ok);
  EXPECT_EQ(backend.write(now, 5000, command), hal::HalStatus::wrong_state);
  EXPECT_EQ(backend.deactivate(), hal::HalStatus::wrong_state);
}

}  // namespace
}  // namespace walkreach
