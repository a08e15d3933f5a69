#include "firmware/canopen/nmt.hpp"

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {

const char* name(NmtCommand c) {
  switch (c) {
    case NmtCommand::start: return "start";
    case NmtCommand::stop: return "stop";
    case NmtCommand::enter_pre_operational: return "enter_pre_operational";
    case NmtCommand::reset_node: return "reset_node";
    case NmtCommand::reset_communication: return "reset_communication";
  }
  return "unknown";
}

const char* name(NmtState s) {
  switch (s) {
    case NmtState::boot_up: return "boot_up";
    case NmtState::stopped: return "stopped";
    case NmtState::operational: return "operational";
    case NmtState::pre_operational: return "pre_operational";
  }
  return "unknown";
}

const char* name(HeartbeatEventKind k) {
  switch (k) {
    case HeartbeatEventKind::none: return "none";
    case HeartbeatEventKind::lost: return "lost";
    case HeartbeatEventKind::rebooted: return "rebooted";
    case HeartbeatEventKind::left_operational: return "left_operational";
  }
  return "unknown";
}

CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id) {
  CanFrame f;
  f.id = kNmtId;
  f.dlc = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node_id;
  return f;
}

FrameStatus decode_nmt(const CanFrame& f, NmtCommand& command, std::uint8_t& node_id) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id != kNmtId) return FrameStatus::wrong_id;
  if (f.dlc != 2) return FrameStatus::wrong_dlc;
  switch (f.data[0]) {
    case 0x01: case 0x02: case 0x80: case 0x81: case 0x82: break;
    default: return FrameStatus::bad_value;
  }
  if (f.data[1] > kMaxNodeId) return FrameStatus::bad_value;
  command = static_cast<NmtCommand>(f.data[0]);
  node_id = f.data[1];
  return FrameStatus::ok;
}

CanFrame encode_sync() {
  CanFrame f;
  f.id = kSyncId;
  f.dlc = 0;
  return f;
}

CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) {
  CanFrame f;
  f.id = kHeartbeatBase + node_id;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

FrameStatus decode_heartbeat(const CanFrame& f, std::uint8_t& node_id, NmtState& state) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id <= kHeartbeatBase || f.id > kHeartbeatBase + kMaxNodeId) return FrameStatus::wrong_id;
  if (f.dlc != 1) return FrameStatus::wrong_dlc;
  switch (f.data[0]) {
    case 0x00: case 0x04: case 0x05: case 0x7F: break;
    default: return FrameStatus::bad_value;
  }
  node_id = static_cast<std::uint8_t>(f.id - kHeartbeatBase);
  state = static_cast<NmtState>(f.data[0]);
  return FrameStatus::ok;
}

CanFrame encode_emcy(const Emergency& e) {
  CanFrame f;
  f.id = kEmcyBase + e.node_id;
  f.dlc = 8;
  put_u16(f.data, e.error_code);
  f.data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.manufacturer[i];
  return f;
}

FrameStatus decode_emcy(const CanFrame& f, Emergency& out) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id <= kEmcyBase || f.id > kEmcyBase + kMaxNodeId) return FrameStatus::wrong_id;  // 0x080 is SYNC
  if (f.dlc != 8) return FrameStatus::wrong_dlc;
  out.node_id = static_cast<std::uint8_t>(f.id - kEmcyBase);
  out.error_code = get_u16(f.data);
  out.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out.manufacturer[i] = f.data[3 + i];
  return FrameStatus::ok;
}

const char* describe_emcy(std::uint16_t code) {
  // CiA 301 Table 21 (classes by high byte) and the CiA 402 codes the drives here send.
  switch (code) {
    case 0x0000: return "error reset or no error";
    case 0x2310: return "continuous over-current (device output side)";
    case 0x3210: return "DC link over-voltage";
    case 0x3220: return "DC link under-voltage";
    case 0x4310: return "drive temperature excess";
    case 0x8110: return "CAN overrun (objects lost)";
    case 0x8120: return "CAN in error passive mode";
    case 0x8130: return "life guard or heartbeat error";
    case 0x8140: return "recovered from bus off";
    case 0x8611: return "following error (position)";
    case 0x8612: return "reference limit (position out of range)";
    default: break;
  }
  switch (code >> 12) {
    case 0x1: return "generic error";
    case 0x2: return "current";
    case 0x3: return "voltage";
    case 0x4: return "temperature";
    case 0x5: return "device hardware";
    case 0x6: return "device software";
    case 0x7: return "additional modules";
    case 0x8: return "monitoring";
    case 0x9: return "external error";
    case 0xF: return (code >> 8) == 0xFF ? "device specific" : "additional functions";
    default: return "unknown error class";
  }
}

bool HeartbeatConsumer::configure(const std::uint8_t* node_ids, int count, std::uint32_t consumer_time_us) {
  if (count < 0 || count > kMaxNodes || consumer_time_us == 0) return false;
  for (int i = 0; i < count; ++i)
    if (node_ids[i] == 0 || node_ids[i] > kMaxNodeId) return false;
  for (int i = 0; i < count; ++i) nodes_[i] = Entry{node_ids[i], false, false, NmtState::boot_up, 0};
  count_ = count;
  timeout_us_ = consumer_time_us;
  return true;
}

int HeartbeatConsumer::index_of(std::uint8_t node_id) const {
  for (int i = 0; i < count_; ++i)
    if (nodes_[i].node_id == node_id) return i;
  return -1;
}

HeartbeatEvent HeartbeatConsumer::on_heartbeat(std::uint8_t node_id, NmtState state, std::uint64_t now_us) {
  const int i = index_of(node_id);
  if (i < 0) return {};
  Entry& e = nodes_[i];
  HeartbeatEvent event{};
  if (e.heard && state == NmtState::boot_up) event = {HeartbeatEventKind::rebooted, node_id};
  else if (e.heard && e.state == NmtState::operational && state != NmtState::operational)
    event = {HeartbeatEventKind::left_operational, node_id};
  e.heard = true;
  e.lost = false;
  e.state = state;
  e.last_us = now_us;
  return event;
}

HeartbeatEvent HeartbeatConsumer::process(std::uint64_t now_us) {
  for (int i = 0; i < count_; ++i) {
    Entry& e = nodes_[i];
    if (!e.heard || e.lost) continue;
    if (now_us > e.last_us && now_us - e.last_us > timeout_us_) {
      e.lost = true;
      return {HeartbeatEventKind::lost, e.node_id};
    }
  }
  return {};
}

bool HeartbeatConsumer::all_heard() const {
  for (int i = 0; i < count_; ++i)
    if (!nodes_[i].heard) return false;
  return true;
}

bool HeartbeatConsumer::all_in(NmtState state) const {
  for (int i = 0; i < count_; ++i)
    if (!nodes_[i].heard || nodes_[i].lost || nodes_[i].state != state) return false;
  return true;
}

bool HeartbeatConsumer::all_alive_in(NmtState state) const {
  for (int i = 0; i < count_; ++i)
    if (nodes_[i].heard && !nodes_[i].lost && nodes_[i].state != state) return false;
  return true;
}

NmtState HeartbeatConsumer::state_of(std::uint8_t node_id) const {
  const int i = index_of(node_id);
  return i < 0 ? NmtState::boot_up : nodes_[i].state;
}

bool HeartbeatConsumer::heard(std::uint8_t node_id) const {
  const int i = index_of(node_id);
  return i >= 0 && nodes_[i].heard && !nodes_[i].lost;
}

}  // namespace walkreach::canopen
