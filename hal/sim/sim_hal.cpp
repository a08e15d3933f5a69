#include "hal/sim/sim_hal.hpp"

#include <cmath>

namespace walkreach::hal {

SimHal::SimHal(sim::Simulation& sim, std::uint32_t period_us) : sim_(sim), period_us_(period_us) {}

HalStatus SimHal::configure() {
  if (lifecycle_ != Lifecycle::unconfigured) return HalStatus::wrong_state;
  if (sim_.joint_count() > kMaxJoints || period_us_ == 0) return HalStatus::device_fault;
  // the control period must be a whole number of physics steps (lockstep)
  const double steps = static_cast<double>(period_us_) * 1e-6 / sim_.config().physics_dt;
  steps_per_tick_ = static_cast<int>(std::lround(steps));
  if (steps_per_tick_ < 1 || std::fabs(steps - steps_per_tick_) > 1e-9) return HalStatus::device_fault;
  sim_.set_enabled(false);  // inactive: the servos hold the measured posture
  lifecycle_ = Lifecycle::inactive;
  return HalStatus::ok;
}

HalStatus SimHal::activate() {
  if (lifecycle_ != Lifecycle::inactive) return HalStatus::wrong_state;
  const sim::SimSensors& s = sim_.sensors();
  sim_.set_enabled(true);
  for (int i = 0; i < sim_.joint_count(); ++i) q_buffer_[i] = s.q[static_cast<std::size_t>(i)];
  sim_.set_targets(q_buffer_, 0.0);  // seed targets from the measured positions: no jump
  lifecycle_ = Lifecycle::active;
  return HalStatus::ok;
}

HalStatus SimHal::deactivate() {
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  sim_.set_enabled(false);  // controlled stop: hold where it is
  lifecycle_ = Lifecycle::inactive;
  return HalStatus::ok;
}

HalStatus SimHal::wait_next_tick(std::uint64_t& now_us) {
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  if (sim_.stopped()) {
    now_us = ticks_ * period_us_;
    return HalStatus::stopped;
  }
  for (int k = 0; k < steps_per_tick_; ++k) {
    if (!sim_.step()) break;
    if (observer_) observer_->on_physics_step(sim_);
  }
  ++ticks_;
  now_us = ticks_ * period_us_;
  return sim_.stopped() ? HalStatus::stopped : HalStatus::ok;
}

HalStatus SimHal::read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) {
  (void)dt_us;
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  const sim::SimSensors& s = sim_.sensors();
  const int n = sim_.joint_count();
  out.stamp_us = now_us;
  out.joint_count = n;
  out.joint_valid_mask = n >= 32 ? 0xFFFFFFFFu : ((1u << n) - 1u);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.q[i] = s.q[k];
    out.dq[i] = s.dq[k];
    out.tau[i] = s.tau[k];
  }
  for (int f = 0; f < 2; ++f)
    for (int a = 0; a < 3; ++a) {
      out.foot_wrench[f].force[a] = s.ft[static_cast<std::size_t>(f)].force[a];
      out.foot_wrench[f].torque[a] = s.ft[static_cast<std::size_t>(f)].torque[a];
    }
  out.imu.orientation_wxyz[0] = s.imu_orientation.w();
  out.imu.orientation_wxyz[1] = s.imu_orientation.x();
  out.imu.orientation_wxyz[2] = s.imu_orientation.y();
  out.imu.orientation_wxyz[3] = s.imu_orientation.z();
  for (int a = 0; a < 3; ++a) {
    out.imu.angular_velocity[a] = s.imu_angular_velocity[a];
    out.imu.linear_acceleration[a] = s.imu_linear_acceleration[a];
  }
  return HalStatus::ok;
}

HalStatus SimHal::write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) {
  (void)now_us;
  (void)dt_us;
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  const int n = sim_.joint_count();
  if (command.joint_count != n) return HalStatus::invalid_command;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(command.q_ref[i])) return HalStatus::invalid_command;  // nothing applied
  if (!command.enable) {
    sim_.set_enabled(false);
    return HalStatus::ok;
  }
  sim_.set_enabled(true);
  // CiA 402 cyclic synchronous position: the drive interpolates to the new target over one period
  sim_.set_targets(command.q_ref, static_cast<double>(period_us_) * 1e-6);
  return HalStatus::ok;
}

bool SimHal::push_goal(const Goal& goal) { return goals_.push(goal); }

bool SimHal::poll_goal(Goal& out) { return goals_.pop(out); }

}  // namespace walkreach::hal
