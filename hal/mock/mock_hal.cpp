#include "hal/mock/mock_hal.hpp"

#include <cmath>
#include <ctime>

namespace walkreach::hal {
namespace {

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

constexpr double kGravity = 9.81;  // [m/s^2]

}  // namespace

MockHal::MockHal(const MockConfig& config) : config_(config) {
  if (config_.joint_count < 0) config_.joint_count = 0;
  if (config_.joint_count > kMaxJoints) config_.joint_count = kMaxJoints;
}

HalStatus MockHal::configure() {
  if (lifecycle_ != Lifecycle::unconfigured) return HalStatus::wrong_state;
  for (int i = 0; i < config_.joint_count; ++i) {
    q_[i] = config_.initial_q[i];
    dq_[i] = 0.0;
    q_ref_[i] = q_[i];
  }
  now_us_ = 0;
  last_integrated_us_ = 0;
  next_deadline_ns_ = monotonic_ns();
  lifecycle_ = Lifecycle::inactive;
  return HalStatus::ok;
}

HalStatus MockHal::activate() {
  if (lifecycle_ != Lifecycle::inactive) return HalStatus::wrong_state;
  for (int i = 0; i < config_.joint_count; ++i) q_ref_[i] = q_[i];  // seed targets: no jump
  lifecycle_ = Lifecycle::active;
  return HalStatus::ok;
}

HalStatus MockHal::deactivate() {
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  for (int i = 0; i < config_.joint_count; ++i) q_ref_[i] = q_[i];  // hold where it is
  lifecycle_ = Lifecycle::inactive;
  return HalStatus::ok;
}

void MockHal::integrate(double dt_s) {
  if (dt_s <= 0.0) return;
  const double alpha = 1.0 - std::exp(-dt_s / config_.servo_time_constant_s);
  for (int i = 0; i < config_.joint_count; ++i) {
    const double limit = config_.velocity_limit[i] > 0.0 ? config_.velocity_limit[i] : 10.0;
    double step = alpha * (q_ref_[i] - q_[i]);
    const double max_step = limit * dt_s;
    if (step > max_step) step = max_step;
    if (step < -max_step) step = -max_step;
    q_[i] += step;
    dq_[i] = step / dt_s;
  }
}

HalStatus MockHal::wait_next_tick(std::uint64_t& now_us) {
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  HalStatus status = HalStatus::ok;
  if (config_.real_time) {
    next_deadline_ns_ += static_cast<std::uint64_t>(config_.period_us) * 1000ull;
    timespec deadline{};
    deadline.tv_sec = static_cast<time_t>(next_deadline_ns_ / 1000000000ull);
    deadline.tv_nsec = static_cast<long>(next_deadline_ns_ % 1000000000ull);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
    }
    const std::uint64_t woke = monotonic_ns();
    if (woke > next_deadline_ns_ + static_cast<std::uint64_t>(config_.period_us) * 1000ull) {
      ++late_ticks_;  // a whole period late: resynchronise rather than burst
      next_deadline_ns_ = woke;
      status = HalStatus::deadline_missed;
    }
  }
  now_us_ += config_.period_us;
  now_us = now_us_;
  return status;
}

HalStatus MockHal::read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) {
  (void)dt_us;
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  integrate(static_cast<double>(now_us - last_integrated_us_) * 1e-6);
  last_integrated_us_ = now_us;
  out.stamp_us = now_us;
  out.joint_count = config_.joint_count;
  out.joint_valid_mask = config_.joint_count >= 32 ? 0xFFFFFFFFu : ((1u << config_.joint_count) - 1u);
  for (int i = 0; i < config_.joint_count; ++i) {
    out.q[i] = q_[i];
    out.dq[i] = dq_[i];
    out.tau[i] = config_.stiffness * (q_ref_[i] - q_[i]);
  }
  for (Wrench& w : out.foot_wrench) {
    w = Wrench{{0.0, 0.0, 0.5 * config_.robot_mass_kg * kGravity}, {0.0, 0.0, 0.0}};
  }
  out.imu = ImuReading{{1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, kGravity}};
  return HalStatus::ok;
}

HalStatus MockHal::write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) {
  (void)now_us;
  (void)dt_us;
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  if (command.joint_count != config_.joint_count) return HalStatus::invalid_command;
  for (int i = 0; i < config_.joint_count; ++i)
    if (!std::isfinite(command.q_ref[i])) return HalStatus::invalid_command;  // nothing applied
  if (!command.enable) {
    for (int i = 0; i < config_.joint_count; ++i) q_ref_[i] = q_[i];
    return HalStatus::ok;
  }
  for (int i = 0; i < config_.joint_count; ++i) q_ref_[i] = command.q_ref[i];
  return HalStatus::ok;
}

bool MockHal::push_goal(const Goal& goal) { return goals_.push(goal); }

bool MockHal::poll_goal(Goal& out) { return goals_.pop(out); }

}  // namespace walkreach::hal
