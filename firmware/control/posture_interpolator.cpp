#include "firmware/control/posture_interpolator.hpp"

#include <cmath>

namespace walkreach::control {

void PostureInterpolator::hold(const double* q, int joint_count) {
  joint_count_ = joint_count;
  for (int i = 0; i < joint_count_; ++i) q_start_[i] = q_goal_[i] = q_now_[i] = q[i];
  elapsed_s_ = duration_s_ = 0.0;
}

Status PostureInterpolator::start(const double* q_target, double duration_s, const double* velocity_limit) {
  if (!std::isfinite(duration_s) || duration_s < 0.0) return Status::invalid_argument;
  for (int i = 0; i < joint_count_; ++i)
    if (!std::isfinite(q_target[i])) return Status::invalid_argument;
  double duration = duration_s;
  for (int i = 0; i < joint_count_; ++i) {
    const double limit = velocity_limit[i];
    if (limit > 0.0) {
      const double needed = 1.875 * std::fabs(q_target[i] - q_now_[i]) / limit;  // min-jerk peak
      if (needed > duration) duration = needed;
    }
  }
  for (int i = 0; i < joint_count_; ++i) {
    q_start_[i] = q_now_[i];
    q_goal_[i] = q_target[i];
  }
  elapsed_s_ = 0.0;
  duration_s_ = duration;
  if (duration_s_ <= 0.0)  // no time asked and no velocity limit: the target holds at once
    for (int i = 0; i < joint_count_; ++i) q_now_[i] = q_goal_[i];
  return Status::ok;
}

void PostureInterpolator::step(double dt_s, double* q_out) {
  if (elapsed_s_ < duration_s_) {
    elapsed_s_ += dt_s;
    // a transition lasting a whole number of ticks ends on its last tick despite rounding
    if (elapsed_s_ >= duration_s_ - 1e-9) elapsed_s_ = duration_s_;
    const double s = elapsed_s_ / duration_s_;
    const double blend = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));  // minimum jerk
    for (int i = 0; i < joint_count_; ++i) q_now_[i] = q_start_[i] + blend * (q_goal_[i] - q_start_[i]);
  }
  for (int i = 0; i < joint_count_; ++i) q_out[i] = q_now_[i];
}

}  // namespace walkreach::control
