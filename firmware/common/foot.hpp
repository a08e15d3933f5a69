// The one foot identifier of the project (the WPG, the planner, the controller, the HAL,
// the simulator). The values follow the HAL's sensor layout (hal/types.hpp:
// SensorFrame::foot_wrench[0] is the right ankle, [1] the left one), so a Foot indexes
// every per-foot array directly: foot_wrench[index(Foot::left)], WpgData::feet[index(f)].
#pragma once

#include <cstdint>

namespace walkreach {

enum class Foot : std::uint8_t { right = 0, left = 1 };

constexpr int index(Foot f) { return static_cast<int>(f); }
constexpr Foot other(Foot f) { return f == Foot::right ? Foot::left : Foot::right; }

constexpr const char* name(Foot f) {
  switch (f) {
    case Foot::right: return "right";
    case Foot::left: return "left";
  }
  return "unknown";
}

}  // namespace walkreach
