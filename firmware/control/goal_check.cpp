#include "firmware/control/goal_check.hpp"

#include <cmath>

namespace walkreach::control {

GoalVerdict check_goal(const hal::Goal& goal, bool has_active, std::uint16_t active_sequence) {
  if (!std::isfinite(goal.drawer_distance_m) || !std::isfinite(goal.lateral_offset_m) ||
      !std::isfinite(goal.object_depth_m))
    return GoalVerdict::non_finite;
  if (goal.drawer_distance_m < kMinDrawerDistance || goal.drawer_distance_m > kMaxDrawerDistance)
    return GoalVerdict::distance_out_of_range;
  if (std::fabs(goal.lateral_offset_m) > kMaxLateralOffset) return GoalVerdict::lateral_out_of_range;
  if (goal.object_depth_m < kMinObjectDepth || goal.object_depth_m > kMaxObjectDepth)
    return GoalVerdict::depth_out_of_range;
  if (has_active && goal.sequence == active_sequence) return GoalVerdict::stale_sequence;
  return GoalVerdict::accepted;
}

}  // namespace walkreach::control
