#include "firmware/canopen/node_frames.hpp"

#include <cmath>
#include <limits>

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {
namespace {

double mm_field(std::int16_t v) {
  return v == kNotANumber16 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(v) * 1e-3;
}

bool to_mm(double metres, std::int16_t& out) {
  if (!std::isfinite(metres)) return false;
  const double mm = std::round(metres * 1e3);
  if (mm < -32767.0 || mm > 32767.0) return false;
  out = static_cast<std::int16_t>(mm);
  return true;
}

FrameStatus check(const CanFrame& f, std::uint32_t id, std::uint8_t dlc) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id != id) return FrameStatus::wrong_id;
  if (f.dlc != dlc) return FrameStatus::wrong_dlc;
  return FrameStatus::ok;
}

}  // namespace

FrameStatus decode_goal(const CanFrame& f, hal::Goal& out) {
  const FrameStatus s = check(f, kGoalId, 8);
  if (s != FrameStatus::ok) return s;
  out.drawer_distance_m = mm_field(get_i16(f.data));
  out.lateral_offset_m = mm_field(get_i16(f.data + 2));
  out.object_depth_m = mm_field(get_i16(f.data + 4));
  out.sequence = get_u16(f.data + 6);
  return FrameStatus::ok;
}

FrameStatus encode_goal(const hal::Goal& g, CanFrame& out) {
  std::int16_t d, l, z;
  if (!to_mm(g.drawer_distance_m, d) || !to_mm(g.lateral_offset_m, l) || !to_mm(g.object_depth_m, z))
    return FrameStatus::bad_value;
  out = CanFrame{};
  out.id = kGoalId;
  out.dlc = 8;
  put_i16(out.data, d);
  put_i16(out.data + 2, l);
  put_i16(out.data + 4, z);
  put_u16(out.data + 6, g.sequence);
  return FrameStatus::ok;
}

const char* name(NodeCommand c) {
  switch (c) {
    case NodeCommand::posture: return "posture";
    case NodeCommand::stop: return "stop";
    case NodeCommand::resume: return "resume";
  }
  return "unknown";
}

const char* name(PostureId p) {
  switch (p) {
    case PostureId::half_sitting: return "half_sitting";
    case PostureId::reach_ready: return "reach_ready";
    case PostureId::arms_down: return "arms_down";
  }
  return "unknown";
}

FrameStatus decode_command(const CanFrame& f, NodeCommand& command, std::uint8_t& argument) {
  const FrameStatus s = check(f, kCommandId, 2);
  if (s != FrameStatus::ok) return s;
  if (f.data[0] < 1 || f.data[0] > 3) return FrameStatus::bad_value;
  command = static_cast<NodeCommand>(f.data[0]);
  argument = f.data[1];
  return FrameStatus::ok;
}

CanFrame encode_command(NodeCommand command, std::uint8_t argument) {
  CanFrame f;
  f.id = kCommandId;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = argument;
  return f;
}

const char* name(NodeState s) {
  switch (s) {
    case NodeState::idle: return "idle";
    case NodeState::standing: return "standing";
    case NodeState::moving: return "moving";
    case NodeState::stopped: return "stopped";
    case NodeState::walking: return "walking";
    case NodeState::reaching: return "reaching";
    case NodeState::holding: return "holding";
    case NodeState::returning: return "returning";
  }
  return "unknown";
}

const char* name(RejectReason r) {
  switch (r) {
    case RejectReason::accepted: return "accepted";
    case RejectReason::non_finite: return "non_finite";
    case RejectReason::distance_out_of_range: return "distance_out_of_range";
    case RejectReason::lateral_out_of_range: return "lateral_out_of_range";
    case RejectReason::depth_out_of_range: return "depth_out_of_range";
    case RejectReason::stale_sequence: return "stale_sequence";
    case RejectReason::wrong_dlc: return "wrong_dlc";
    case RejectReason::unknown_id: return "unknown_id";
    case RejectReason::rate_limited: return "rate_limited";
    case RejectReason::unknown_command: return "unknown_command";
    case RejectReason::bad_argument: return "bad_argument";
    case RejectReason::not_ready: return "not_ready";
    case RejectReason::not_data: return "not_data";
    case RejectReason::goal_behind: return "goal_behind";
    case RejectReason::goal_unreachable: return "goal_unreachable";
    case RejectReason::busy: return "busy";
  }
  return "unknown";
}

CanFrame encode_reject(const RejectReport& r) {
  CanFrame f;
  f.id = kRejectId;
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(r.reason);
  f.data[1] = r.dlc;
  put_u16(f.data + 2, r.can_id);
  put_u16(f.data + 4, r.sequence);
  put_u16(f.data + 6, r.total);
  return f;
}

FrameStatus decode_reject(const CanFrame& f, RejectReport& out) {
  const FrameStatus s = check(f, kRejectId, 8);
  if (s != FrameStatus::ok) return s;
  out.reason = static_cast<RejectReason>(f.data[0]);
  out.dlc = f.data[1];
  out.can_id = get_u16(f.data + 2);
  out.sequence = get_u16(f.data + 4);
  out.total = get_u16(f.data + 6);
  return FrameStatus::ok;
}

const char* name(RobotFault fault) {
  switch (fault) {
    case RobotFault::none: return "none";
    case RobotFault::heartbeat_lost: return "heartbeat_lost";
    case RobotFault::drive_fault: return "drive_fault";
    case RobotFault::drive_rebooted: return "drive_rebooted";
    case RobotFault::drive_left_operational: return "drive_left_operational";
    case RobotFault::stop_commanded: return "stop_commanded";
    case RobotFault::enable_failed: return "enable_failed";
    case RobotFault::io_error: return "io_error";
    case RobotFault::fell: return "fell";
  }
  return "unknown";
}

CanFrame encode_status(const NodeStatus& s) {
  CanFrame f;
  f.id = kStatusId;
  f.dlc = 8;
  f.data[0] = s.state;
  f.data[1] = static_cast<std::uint8_t>(s.fault);
  f.data[2] = s.fault_node;
  f.data[3] = s.step_index;
  put_u16(f.data + 4, s.goal_sequence);
  f.data[6] = s.flags;
  f.data[7] = s.counter;
  return f;
}

FrameStatus decode_status(const CanFrame& f, NodeStatus& out) {
  const FrameStatus s = check(f, kStatusId, 8);
  if (s != FrameStatus::ok) return s;
  out.state = f.data[0];
  out.fault = static_cast<RobotFault>(f.data[1]);
  out.fault_node = f.data[2];
  out.step_index = f.data[3];
  out.goal_sequence = get_u16(f.data + 4);
  out.flags = f.data[6];
  out.counter = f.data[7];
  return FrameStatus::ok;
}

CanFrame encode_telemetry(const NodeTelemetry& t) {
  CanFrame f;
  f.id = kTelemetryId;
  f.dlc = 8;
  put_i16(f.data, t.zmp_x_decimm);
  put_i16(f.data + 2, t.zmp_y_decimm);
  put_u16(f.data + 4, t.tick_period_us);
  put_u16(f.data + 6, t.late_ticks);
  return f;
}

FrameStatus decode_telemetry(const CanFrame& f, NodeTelemetry& out) {
  const FrameStatus s = check(f, kTelemetryId, 8);
  if (s != FrameStatus::ok) return s;
  out.zmp_x_decimm = get_i16(f.data);
  out.zmp_y_decimm = get_i16(f.data + 2);
  out.tick_period_us = get_u16(f.data + 4);
  out.late_ticks = get_u16(f.data + 6);
  return FrameStatus::ok;
}

CanFrame encode_flash(const FlashReport& r) {
  CanFrame f;
  f.id = kFlashId;
  f.dlc = 8;
  f.data[0] = r.status;
  f.data[1] = r.detail;
  // byte 2: the slot in the low nibble (0xF none), the program in the high nibble
  f.data[2] = static_cast<std::uint8_t>(((r.program & 0x0Fu) << 4) | (r.active_slot > 1 ? 0x0Fu : r.active_slot));
  f.data[3] = r.generation;
  put_u32(f.data + 4, r.active_crc);
  return f;
}

FrameStatus decode_flash(const CanFrame& f, FlashReport& out) {
  const FrameStatus s = check(f, kFlashId, 8);
  if (s != FrameStatus::ok) return s;
  out.status = f.data[0];
  out.detail = f.data[1];
  const std::uint8_t slot = f.data[2] & 0x0Fu;
  if (slot > 1 && slot != 0x0F) return FrameStatus::bad_value;  // A, B or none
  out.active_slot = slot == 0x0F ? 0xFF : slot;
  out.program = static_cast<std::uint8_t>(f.data[2] >> 4);
  out.generation = f.data[3];
  out.active_crc = get_u32(f.data + 4);
  return FrameStatus::ok;
}

}  // namespace walkreach::canopen
