// A classic CAN frame as the protocol code sees it, and little-endian field helpers.
// Pure: the SocketCAN backend converts to and from struct can_frame (hal/socketcan).
#pragma once

#include <cstdint>

namespace walkreach::canopen {

struct CanFrame {
  std::uint32_t id = 0;    // 11-bit identifier (COB-ID); extended/RTR/error frames are flagged below
  std::uint8_t dlc = 0;    // 0..8
  std::uint8_t data[8] = {};
  bool extended = false;   // 29-bit id: never used by walkreach, rejected
  bool remote = false;     // RTR: never used by walkreach, rejected
};

// Why a frame was not decoded. Stable names (logs, status frames).
enum class [[nodiscard]] FrameStatus : std::uint8_t {
  ok = 0,
  wrong_id = 1,     // not the identifier this decoder handles
  wrong_dlc = 2,    // data length differs from the documented length
  bad_value = 3,    // a field holds a value the protocol does not define
  not_data = 4,     // remote, extended or otherwise unusable frame
};

constexpr const char* name(FrameStatus s) {
  switch (s) {
    case FrameStatus::ok: return "ok";
    case FrameStatus::wrong_id: return "wrong_id";
    case FrameStatus::wrong_dlc: return "wrong_dlc";
    case FrameStatus::bad_value: return "bad_value";
    case FrameStatus::not_data: return "not_data";
  }
  return "unknown";
}

// CANopen is little-endian on the wire (CiA 301 7.1.1).
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<std::uint16_t>(p[1]) << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void put_i16(std::uint8_t* p, std::int16_t v) { put_u16(p, static_cast<std::uint16_t>(v)); }
inline void put_i32(std::uint8_t* p, std::int32_t v) { put_u32(p, static_cast<std::uint32_t>(v)); }
inline std::int16_t get_i16(const std::uint8_t* p) { return static_cast<std::int16_t>(get_u16(p)); }
inline std::int32_t get_i32(const std::uint8_t* p) { return static_cast<std::int32_t>(get_u32(p)); }

}  // namespace walkreach::canopen
