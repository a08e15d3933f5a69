// Messages that cross the hardware abstraction: what the firmware reads each tick and
// what it writes. Plain fixed-size structs, no I/O: the firmware libraries may include
// this header; only firmware/app and the backends include hal/hal.hpp.
#pragma once

#include <cstdint>

#include "firmware/common/capacity.hpp"

namespace walkreach::hal {

inline constexpr int kMaxJoints = capacity::kMaxJoints;

// 6-axis force/torque sensor reading, sensor frame. [N], [N m]
struct Wrench {
  double force[3];
  double torque[3];
};

struct ImuReading {
  double orientation_wxyz[4];   // trunk orientation in the world frame (unit quaternion)
  double angular_velocity[3];   // [rad/s], trunk frame
  double linear_acceleration[3];  // [m/s^2], trunk frame, gravity included (specific force)
};

struct SensorFrame {
  std::uint64_t stamp_us = 0;  // [us] time of the reading (backend clock: sim time or monotonic)
  int joint_count = 0;
  double q[kMaxJoints] = {};    // [rad] joint positions, model joint order
  double dq[kMaxJoints] = {};   // [rad/s]
  double tau[kMaxJoints] = {};  // [N m] applied joint torque (servo estimate)
  std::uint32_t joint_valid_mask = 0;  // bit i: joint i read this tick
  Wrench foot_wrench[2] = {};   // [0] right ankle, [1] left ankle, sensor frames
  ImuReading imu = {};
};

struct JointCommand {
  int joint_count = 0;
  double q_ref[kMaxJoints] = {};  // [rad] position targets for position-controlled servos
  bool enable = false;            // false: drives hold / stop (controlled stop)
};

// A task goal for the walking-and-reaching controller (docs/can.md "Node bus": the GOAL frame).
struct Goal {
  double drawer_distance_m = 0.0;  // [m] from the pelvis to the drawer front, walking direction
  double lateral_offset_m = 0.0;   // [m] drawer centre, left positive
  double object_depth_m = 0.0;     // [m] object behind the drawer front
  std::uint16_t sequence = 0;
};

// Typed return codes of every HAL call. Stable names.
enum class [[nodiscard]] HalStatus : std::uint8_t {
  ok = 0,
  wrong_state = 1,     // call not allowed in the current lifecycle state
  io_error = 2,        // socket / device error
  timeout = 3,         // a device did not answer in time
  device_fault = 4,    // a drive reported a fault (EMCY, heartbeat lost)
  deadline_missed = 5, // the tick came later than its period allows (counted, not fatal)
  invalid_command = 6, // NaN or out-of-range target
  stopped = 7,         // the backend ended (simulation finished, robot fell, shutdown)
};

constexpr const char* name(HalStatus s) {
  switch (s) {
    case HalStatus::ok: return "ok";
    case HalStatus::wrong_state: return "wrong_state";
    case HalStatus::io_error: return "io_error";
    case HalStatus::timeout: return "timeout";
    case HalStatus::device_fault: return "device_fault";
    case HalStatus::deadline_missed: return "deadline_missed";
    case HalStatus::invalid_command: return "invalid_command";
    case HalStatus::stopped: return "stopped";
  }
  return "unknown";
}

// Lifecycle, after ros2_control: unconfigured -> (configure) -> inactive: communication up,
// states readable -> (activate) -> active: motion allowed -> (deactivate) -> inactive.
enum class Lifecycle : std::uint8_t { unconfigured = 0, inactive = 1, active = 2 };

constexpr const char* name(Lifecycle s) {
  switch (s) {
    case Lifecycle::unconfigured: return "unconfigured";
    case Lifecycle::inactive: return "inactive";
    case Lifecycle::active: return "active";
  }
  return "unknown";
}

}  // namespace walkreach::hal
