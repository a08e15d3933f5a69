// Mock backend: a real backend with simple physics, for the firmware app and tests that
// need no simulator. Each joint is a first-order, velocity-limited servo tracking its
// target; the feet carry the robot's weight evenly; the trunk is upright. Time is either
// virtual (lockstep: every wait_next_tick() advances by one period) or real
// (CLOCK_MONOTONIC, absolute clock_nanosleep deadlines).
#pragma once

#include <cstdint>

#include "hal/goal_queue.hpp"
#include "hal/hal.hpp"

namespace walkreach::hal {

struct MockConfig {
  int joint_count = 30;
  double initial_q[kMaxJoints] = {};          // [rad] measured positions at configure()
  double servo_time_constant_s = 0.02;        // [s] first-order lag of each servo
  double velocity_limit[kMaxJoints] = {};     // [rad/s]; 0 means 10 rad/s
  double stiffness = 300.0;                   // [N m / rad] torque estimate from tracking error
  double robot_mass_kg = 58.0;
  std::uint32_t period_us = capacity::kControlPeriodUs;
  bool real_time = false;                     // false: lockstep virtual time
};

class MockHal final : public HardwareInterface {
 public:
  explicit MockHal(const MockConfig& config);

  HalStatus configure() override;
  HalStatus activate() override;
  HalStatus deactivate() override;
  Lifecycle lifecycle() const override { return lifecycle_; }
  HalStatus wait_next_tick(std::uint64_t& now_us) override;
  HalStatus read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) override;
  HalStatus write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) override;
  [[nodiscard]] bool poll_goal(Goal& out) override;
  int joint_count() const override { return config_.joint_count; }
  const char* backend_name() const override { return "mock"; }

  // Test and script hooks.
  [[nodiscard]] bool push_goal(const Goal& goal);  // false when the 8-entry queue is full
  std::uint32_t late_ticks() const { return late_ticks_; }
  const double* targets() const { return q_ref_; }

 private:
  void integrate(double dt_s);

  MockConfig config_;
  Lifecycle lifecycle_ = Lifecycle::unconfigured;
  double q_[kMaxJoints] = {};
  double dq_[kMaxJoints] = {};
  double q_ref_[kMaxJoints] = {};
  std::uint64_t now_us_ = 0;
  std::uint64_t next_deadline_ns_ = 0;
  std::uint64_t last_integrated_us_ = 0;
  std::uint32_t late_ticks_ = 0;
  GoalQueue goals_;
};

}  // namespace walkreach::hal
