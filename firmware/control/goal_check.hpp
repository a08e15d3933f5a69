// Validation of task goals before they reach the planner. A rejected goal leaves the
// active goal untouched; the reason is reported in the status frame.
#pragma once

#include <cstdint>

#include "hal/types.hpp"

namespace walkreach::control {

enum class [[nodiscard]] GoalVerdict : std::uint8_t {
  accepted = 0,
  non_finite = 1,             // NaN or infinity in a field
  distance_out_of_range = 2,  // drawer distance outside [kMinDistance, kMaxDistance]
  lateral_out_of_range = 3,
  depth_out_of_range = 4,
  stale_sequence = 5,         // sequence number equal to the active goal's (duplicate)
};

constexpr const char* name(GoalVerdict v) {
  switch (v) {
    case GoalVerdict::accepted: return "accepted";
    case GoalVerdict::non_finite: return "non_finite";
    case GoalVerdict::distance_out_of_range: return "distance_out_of_range";
    case GoalVerdict::lateral_out_of_range: return "lateral_out_of_range";
    case GoalVerdict::depth_out_of_range: return "depth_out_of_range";
    case GoalVerdict::stale_sequence: return "stale_sequence";
  }
  return "unknown";
}

// Goal ranges the controller accepts. [m]. The planner is tested from 1.5 m to 4 m
// (docs/planner.md); the range is wider so a close or far goal is planned, not refused.
inline constexpr double kMinDrawerDistance = 0.3;
inline constexpr double kMaxDrawerDistance = 8.0;
inline constexpr double kMaxLateralOffset = 1.0;
inline constexpr double kMinObjectDepth = 0.0;
inline constexpr double kMaxObjectDepth = 0.5;

GoalVerdict check_goal(const hal::Goal& goal, bool has_active, std::uint16_t active_sequence);

}  // namespace walkreach::control
