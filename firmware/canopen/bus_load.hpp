// Worst-case CAN bus load (docs/can.md "Bus split"). A classic base frame with s data
// bytes has 47 + 8 s bits including the 3-bit interframe space, of which 34 + 8 s are
// subject to bit stuffing; in the worst case one stuff bit follows every 4 bits after
// the first 5 (Davis, Burns, Bril, Lukkien, "CAN schedulability analysis: refuted,
// revisited and revised", Real-Time Systems 35, 2007, eq. 1):
//   bits(s) = 8 s + 47 + floor((34 + 8 s - 1) / 4)
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::canopen {

// Exact length on the wire of one classic base-format data frame, stuff bits counted on
// the real bit stream (SOF .. CRC-15), plus CRC delimiter, ACK, EOF and the 3-bit
// interframe space. Used to turn frames counted on vcan into a measured bus load.
std::uint32_t exact_frame_bits(const CanFrame& frame);

constexpr std::uint32_t worst_case_frame_bits(std::uint32_t data_bytes) {
  return 8u * data_bytes + 47u + (34u + 8u * data_bytes - 1u) / 4u;
}

// Traffic of one drive bus over one 5 ms SYNC period.
struct BusTraffic {
  std::uint32_t drives = 0;
  std::uint32_t period_us = 5000;              // SYNC period
  std::uint32_t heartbeat_period_us = 100000;  // each drive's heartbeat (0x1017)
  std::uint32_t bitrate = 1000000;             // [bit/s]
  std::uint32_t extra_bits_per_period = 0;     // other traffic (e.g. the master heartbeat)
};

// Worst-case load in [0, 1]: SYNC (0 bytes) + per drive RPDO1 (6 bytes) + TPDO1 (8 bytes)
// every period, plus heartbeats (1 byte) averaged over the period.
constexpr double worst_case_load(const BusTraffic& t) {
  const double per_period = static_cast<double>(worst_case_frame_bits(0)) +
                            static_cast<double>(t.drives) * (worst_case_frame_bits(6) + worst_case_frame_bits(8)) +
                            static_cast<double>(t.drives) * worst_case_frame_bits(1) *
                                (static_cast<double>(t.period_us) / static_cast<double>(t.heartbeat_period_us)) +
                            static_cast<double>(t.extra_bits_per_period);
  return per_period / (static_cast<double>(t.bitrate) * static_cast<double>(t.period_us) * 1e-6);
}

}  // namespace walkreach::canopen
