// Joint-space posture transitions: a minimum-jerk profile from the posture held at the
// start to a target posture, stretched so that no joint exceeds its velocity limit (the
// peak velocity of a minimum-jerk profile is 1.875 * distance / duration).
#pragma once

#include "firmware/common/capacity.hpp"
#include "firmware/common/status.hpp"

namespace walkreach::control {

class PostureInterpolator {
 public:
  // Holds `q` from now on.
  void hold(const double* q, int joint_count);
  // Starts a transition to q_target lasting at least duration_s. Returns invalid_argument for
  // a non-finite target or duration, leaving the current motion running.
  Status start(const double* q_target, double duration_s, const double* velocity_limit);
  // Advances by dt_s and writes the posture into q_out.
  void step(double dt_s, double* q_out);
  bool moving() const { return elapsed_s_ < duration_s_; }
  double duration_s() const { return duration_s_; }

 private:
  int joint_count_ = 0;
  double q_start_[capacity::kMaxJoints] = {};
  double q_goal_[capacity::kMaxJoints] = {};
  double q_now_[capacity::kMaxJoints] = {};
  double elapsed_s_ = 0.0;
  double duration_s_ = 0.0;
};

}  // namespace walkreach::control
