// Process data of the sensor nodes on the drive buses (docs/can.md "Sensor nodes"): the two
// ankle force/torque sensors and the trunk IMU, CANopen slaves that send their TPDOs on
// SYNC, as the drives do. All fields little-endian int16, saturating:
//   F/T  TPDO1 (0x180 + node, 8 bytes): Fx Fy Fz [0.1 N] | Tx [0.01 N m]
//        TPDO2 (0x280 + node, 4 bytes): Ty Tz [0.01 N m]
//   IMU  TPDO1 (0x180 + node, 8 bytes): orientation w x y z [1/32767] (world <- IMU)
//        TPDO2 (0x280 + node, 6 bytes): angular velocity x y z [1e-3 rad/s], IMU frame
//        TPDO3 (0x380 + node, 6 bytes): specific force x y z [0.01 m/s^2], IMU frame
// A node sends the frames of one SYNC back to back; a reader takes a sample only when every
// frame of it came since its last read (a lost frame makes the sample stale, not mixed).
#pragma once

#include <cstdint>

#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/can_frame.hpp"

namespace walkreach::canopen {

// Node ids (docs/can.md "Sensor nodes"): above the 30 drives (1-30), on the drive buses.
inline constexpr std::uint8_t kRightFootSensorNode = 0x28;  // drive bus 0 (RLEG)
inline constexpr std::uint8_t kLeftFootSensorNode = 0x29;   // drive bus 1 (LLEG)
inline constexpr std::uint8_t kImuNode = 0x2A;              // drive bus 0 (CHEST)

inline constexpr double kForceScale = 10.0;          // [counts per N]
inline constexpr double kTorqueScale = 100.0;        // [counts per N m]
inline constexpr double kQuaternionScale = 32767.0;  // [counts per unit]
inline constexpr double kGyroScale = 1000.0;         // [counts per rad/s]
inline constexpr double kAccelScale = 100.0;         // [counts per m/s^2]

struct WrenchSample {
  double force[3] = {};   // [N], sensor frame
  double torque[3] = {};  // [N m], sensor frame
};

struct ImuSample {
  double orientation_wxyz[4] = {1.0, 0.0, 0.0, 0.0};
  double angular_velocity[3] = {};    // [rad/s]
  double linear_acceleration[3] = {};  // [m/s^2]
};

inline constexpr int kWrenchFrames = 2;
inline constexpr int kImuFrames = 3;

// Worst-case bits per SYNC period on the wire (docs/can.md "Load per bus"): one F/T sensor
// (8 + 4 data bytes), the IMU (8 + 6 + 6); for BusTraffic::extra_bits_per_period.
inline constexpr std::uint32_t kWrenchBitsPerPeriod = worst_case_frame_bits(8) + worst_case_frame_bits(4);
inline constexpr std::uint32_t kImuBitsPerPeriod = worst_case_frame_bits(8) + 2 * worst_case_frame_bits(6);

// Encoders: bad_value (and no frame written) when any field is not finite; finite values
// beyond a field's range saturate at it.
FrameStatus encode_wrench(std::uint8_t node_id, const WrenchSample& sample, CanFrame out[kWrenchFrames]);
FrameStatus encode_imu(std::uint8_t node_id, const ImuSample& sample, CanFrame out[kImuFrames]);

// Decoders, one frame at a time into the sample being assembled; `part` says which frame it
// was (0: TPDO1, 1: TPDO2, 2: TPDO3). wrong_id for a function code the node does not send,
// wrong_dlc for a length that is not the documented one, not_data for a remote or extended
// frame; the sample is then unchanged.
FrameStatus decode_wrench_part(const CanFrame& frame, std::uint8_t& node_id, int& part, WrenchSample& sample);
FrameStatus decode_imu_part(const CanFrame& frame, std::uint8_t& node_id, int& part, ImuSample& sample);

}  // namespace walkreach::canopen
