// Foot identifier shared by the firmware stages. The values follow the HAL's sensor layout
// (hal/types.hpp: SensorFrame::foot_wrench[0] is the right ankle, [1] the left one), so a
// Foot indexes per-foot arrays directly: foot_wrench[index(Foot::left)].
//
// firmware/wpg/wpg.hpp still has its own wpg::Foot with the opposite numbering
// (left = 0, right = 1): convert between the two by name, never by value.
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
