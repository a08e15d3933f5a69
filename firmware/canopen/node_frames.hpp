// Frames of the controller node (node id 0x10 on the node bus). docs/can.md and
// docs/walkreach.dbc document them bit by bit; the DBC is checked against these codecs in
// tests/can/node_frames_test.cpp.
//
//   0x210 GOAL      host -> ctrl, 8 bytes: distance i16 [mm] | lateral i16 [mm, left +] |
//                   depth i16 [mm] | sequence u16.   -32768 (0x8000) in a field = not a number.
//   0x310 COMMAND   host -> ctrl, 2 bytes: command u8 | argument u8.
//   0x190 STATUS    ctrl -> host, 8 bytes, 10 Hz and on every event.
//   0x290 REJECT    ctrl -> host, 8 bytes, on a rejected frame (at most one per tick).
//   0x390 TELEMETRY ctrl -> host, 8 bytes, 50 Hz.
//   0x490 FLASH     ctrl -> host, 8 bytes, 1 Hz and on every flash event.
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"
#include "hal/types.hpp"

namespace walkreach::canopen {

inline constexpr std::int16_t kNotANumber16 = -32768;  // i16 fields: "not a number / not available"

// ---- GOAL ------------------------------------------------------------------------------
// Decodes into a hal::Goal [m]; a 0x8000 field becomes NaN, which the goal check rejects.
FrameStatus decode_goal(const CanFrame& frame, hal::Goal& out);
// Encodes [m] -> [mm], rounding; NaN or a value outside +-32.767 m -> bad_value.
FrameStatus encode_goal(const hal::Goal& goal, CanFrame& out);

// ---- COMMAND ---------------------------------------------------------------------------
enum class NodeCommand : std::uint8_t {
  posture = 1,      // argument: posture id (PostureId)
  stop = 2,         // controlled stop: hold, refuse motion
  resume = 3,       // leave a stop: reset drive faults, hold the measured posture
};
enum class PostureId : std::uint8_t { half_sitting = 0, reach_ready = 1, arms_down = 2 };
inline constexpr std::uint8_t kPostureCount = 3;
const char* name(NodeCommand c);
const char* name(PostureId p);
FrameStatus decode_command(const CanFrame& frame, NodeCommand& command, std::uint8_t& argument);
CanFrame encode_command(NodeCommand command, std::uint8_t argument);

// ---- REJECT reasons: 0..15 are firmware/control's GoalVerdict values, same numbers ------
enum class RejectReason : std::uint8_t {
  accepted = 0,
  non_finite = 1,
  distance_out_of_range = 2,
  lateral_out_of_range = 3,
  depth_out_of_range = 4,
  stale_sequence = 5,
  wrong_dlc = 16,        // a known id with the wrong data length
  unknown_id = 17,       // an id the controller node does not define
  rate_limited = 18,     // more goals per second than the planner takes (flood)
  unknown_command = 19,
  bad_argument = 20,     // command argument out of range
  not_ready = 21,        // command not possible in the current state (e.g. stopped)
  not_data = 22,         // remote or extended frame
  goal_behind = 23,      // the walking controller: the drawer is behind the pelvis
  goal_unreachable = 24, // the walking controller: the step planner found no step sequence
  busy = 25,             // the walking controller: reaching, holding or returning (goals while standing or walking)
};
const char* name(RejectReason r);

struct RejectReport {
  RejectReason reason = RejectReason::accepted;
  std::uint8_t dlc = 0;          // of the rejected frame
  std::uint16_t can_id = 0;      // of the rejected frame
  std::uint16_t sequence = 0xFFFF;  // goal sequence, 0xFFFF when not a goal
  std::uint16_t total = 0;       // rejects since start, saturating
};
CanFrame encode_reject(const RejectReport& r);
FrameStatus decode_reject(const CanFrame& frame, RejectReport& out);

// ---- STATUS ----------------------------------------------------------------------------
// Robot-level fault that caused a controlled stop. Stable numbers.
enum class RobotFault : std::uint8_t {
  none = 0,
  heartbeat_lost = 1,    // a drive went silent (fault_node says which)
  drive_fault = 2,       // a drive reported EMCY / entered fault
  drive_rebooted = 3,
  drive_left_operational = 4,
  stop_commanded = 5,
  enable_failed = 6,     // a drive did not reach operation enabled
  io_error = 7,
  fell = 8,              // the walking controller measured a fall (IMU tilt; docs/control.md "Falls")
};
const char* name(RobotFault f);

// STATUS state byte: 0-3 the posture controller's ControllerState (firmware/control/
// controller.hpp); 4-7 the walking controller's walking, reaching, holding, returning
// (firmware/control/walking.hpp; its standing is 1, its stopped 3).
enum class NodeState : std::uint8_t {
  idle = 0, standing = 1, moving = 2, stopped = 3, walking = 4, reaching = 5, holding = 6, returning = 7,
};
const char* name(NodeState s);

struct NodeStatus {
  std::uint8_t state = 0;        // NodeState value
  RobotFault fault = RobotFault::none;
  std::uint8_t fault_node = 0;
  std::uint8_t step_index = 0;   // steps completed in the current walk (saturating at 255)
  std::uint16_t goal_sequence = 0;  // active goal
  std::uint8_t flags = 0;        // kFlag* below
  std::uint8_t counter = 0;      // increments with every STATUS frame sent
};
inline constexpr std::uint8_t kFlagHasGoal = 1u << 0;
inline constexpr std::uint8_t kFlagTableActive = 1u << 1;
inline constexpr std::uint8_t kFlagSlotB = 1u << 2;     // active slot is B
inline constexpr std::uint8_t kFlagFlashBusy = 1u << 3;
inline constexpr std::uint8_t kFlagPostureMoving = 1u << 4;
inline constexpr std::uint8_t kFlagModelActive = 1u << 5;  // a model table is active (program 2)
CanFrame encode_status(const NodeStatus& s);
FrameStatus decode_status(const CanFrame& frame, NodeStatus& out);

// ---- TELEMETRY -------------------------------------------------------------------------
struct NodeTelemetry {
  std::int16_t zmp_x_decimm = kNotANumber16;  // [0.1 mm] ZMP (centre of pressure), pelvis frame
  std::int16_t zmp_y_decimm = kNotANumber16;
  std::uint16_t tick_period_us = 0;            // last tick period [us]
  std::uint16_t late_ticks = 0;                // ticks more than 1 ms late, since start
};
CanFrame encode_telemetry(const NodeTelemetry& t);
FrameStatus decode_telemetry(const CanFrame& frame, NodeTelemetry& out);

// ---- FLASH -----------------------------------------------------------------------------
struct FlashReport {
  std::uint8_t status = 0;       // FlashStatus (table_slots.hpp)
  std::uint8_t detail = 0;       // tables::TableStatus when status is table_invalid
  std::uint8_t active_slot = 0xFF;  // 0 = A, 1 = B, 0xFF none (on the bus: 4 bits, 0xF none)
  std::uint8_t generation = 0;   // of the active slot, low byte
  std::uint32_t active_crc = 0;  // CRC-32 trailer of the active table
  // The CiA 302-3 program this report is about (4 bits): 1 the primitive table, 2 the model
  // table (canopen::program_of, firmware/canopen/table_slots.hpp).
  std::uint8_t program = 1;
};
CanFrame encode_flash(const FlashReport& r);
FrameStatus decode_flash(const CanFrame& frame, FlashReport& out);

}  // namespace walkreach::canopen
