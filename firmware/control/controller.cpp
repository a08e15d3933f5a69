#include "firmware/control/controller.hpp"

#include <cmath>

namespace walkreach::control {

Status Controller::configure(const ControllerConfig& config) {
  if (config.joint_count <= 0 || config.joint_count > capacity::kMaxJoints) return Status::capacity_exceeded;
  for (int i = 0; i < config.joint_count; ++i)
    if (!std::isfinite(config.velocity_limit[i]) || config.velocity_limit[i] < 0.0 ||
        !std::isfinite(config.position_min[i]) || !std::isfinite(config.position_max[i]) ||
        config.position_min[i] > config.position_max[i])
      return Status::invalid_argument;
  config_ = config;
  configured_ = true;
  telemetry_ = ControllerTelemetry{};
  return Status::ok;
}

Status Controller::start(const hal::SensorFrame& sensors) {
  if (!configured_) return Status::not_ready;
  if (sensors.joint_count != config_.joint_count) return Status::invalid_argument;
  for (int i = 0; i < config_.joint_count; ++i)
    if (!std::isfinite(sensors.q[i])) return Status::invalid_argument;
  posture_.hold(sensors.q, config_.joint_count);
  for (int i = 0; i < config_.joint_count; ++i) q_cmd_[i] = sensors.q[i];
  telemetry_.state = ControllerState::standing;
  return Status::ok;
}

GoalVerdict Controller::submit_goal(const hal::Goal& goal) {
  const GoalVerdict verdict = check_goal(goal, telemetry_.has_goal, telemetry_.goal.sequence);
  telemetry_.last_verdict = verdict;
  if (verdict != GoalVerdict::accepted) {
    telemetry_.last_rejected = goal;
    ++telemetry_.rejected_goals;
    return verdict;
  }
  telemetry_.goal = goal;
  telemetry_.has_goal = true;
  return verdict;
}

Status Controller::request_posture(const double* q_target, double duration_s) {
  if (telemetry_.state != ControllerState::standing && telemetry_.state != ControllerState::moving)
    return Status::not_ready;
  double clamped[capacity::kMaxJoints];
  for (int i = 0; i < config_.joint_count; ++i) {
    if (!std::isfinite(q_target[i])) return Status::invalid_argument;
    clamped[i] = q_target[i];
    if (config_.position_min[i] < config_.position_max[i]) {
      if (clamped[i] < config_.position_min[i]) clamped[i] = config_.position_min[i];
      if (clamped[i] > config_.position_max[i]) clamped[i] = config_.position_max[i];
    }
  }
  const Status s = posture_.start(clamped, duration_s, config_.velocity_limit);
  if (s == Status::ok) telemetry_.state = ControllerState::moving;
  return s;
}

void Controller::stop() {
  if (telemetry_.state != ControllerState::idle) telemetry_.state = ControllerState::stopped;
}

Status Controller::tick(const hal::SensorFrame& sensors, std::uint64_t now_us, std::uint32_t dt_us,
                        hal::JointCommand& out) {
  (void)now_us;
  out.joint_count = config_.joint_count;
  if (!configured_ || telemetry_.state == ControllerState::idle) {
    out.enable = false;
    for (int i = 0; i < config_.joint_count; ++i) out.q_ref[i] = sensors.q[i];
    return Status::not_ready;
  }
  ++telemetry_.tick;

  bool sensors_ok = sensors.joint_count == config_.joint_count;
  for (int i = 0; sensors_ok && i < config_.joint_count; ++i)
    sensors_ok = std::isfinite(sensors.q[i]) && ((sensors.joint_valid_mask >> i) & 1u);
  if (!sensors_ok) ++telemetry_.sensor_faults;

  if (telemetry_.state == ControllerState::stopped) {
    out.enable = false;
  } else {
    posture_.step(static_cast<double>(dt_us) * 1e-6, q_cmd_);
    telemetry_.state = posture_.moving() ? ControllerState::moving : ControllerState::standing;
    out.enable = true;
  }
  for (int i = 0; i < config_.joint_count; ++i) out.q_ref[i] = q_cmd_[i];
  return sensors_ok ? Status::ok : Status::invalid_argument;
}

}  // namespace walkreach::control
