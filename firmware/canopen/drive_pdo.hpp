// Process data of the CiA 402 drives in cyclic synchronous position mode (docs/can.md).
//   RPDO1 (0x200 + node, 6 bytes): 0x6040 controlword u16 | 0x607A target position i32
//   TPDO1 (0x180 + node, 8 bytes): 0x6041 statusword u16 | 0x6064 position actual i32 |
//                                  0x6077 torque actual i16
// Positions in encoder increments (kCountsPerRadian), torque in per mille of the rated
// torque (0x6076), as the standard defines 0x6077.
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::canopen {

inline constexpr double kCountsPerRadian = 1.0e6;  // [inc/rad] every walkreach drive (1 urad)

struct DriveCommand {
  std::uint16_t x6040_controlword = 0;
  std::int32_t x607a_target_position = 0;  // [inc]
};

struct DriveFeedback {
  std::uint16_t x6041_statusword = 0;
  std::int32_t x6064_position_actual = 0;  // [inc]
  std::int16_t x6077_torque_actual = 0;    // [per mille of 0x6076]
};

CanFrame encode_rpdo1(std::uint8_t node_id, const DriveCommand& command);
FrameStatus decode_rpdo1(const CanFrame& frame, std::uint8_t& node_id, DriveCommand& out);
CanFrame encode_tpdo1(std::uint8_t node_id, const DriveFeedback& feedback);
FrameStatus decode_tpdo1(const CanFrame& frame, std::uint8_t& node_id, DriveFeedback& out);

// [rad] <-> [inc], saturating at the int32 range; NaN -> status bad_value.
FrameStatus radians_to_counts(double radians, std::int32_t& counts);
inline double counts_to_radians(std::int32_t counts) { return static_cast<double>(counts) / kCountsPerRadian; }

}  // namespace walkreach::canopen
