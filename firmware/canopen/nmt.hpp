// NMT master commands, heartbeat producer/consumer and EMCY decoding (CiA 301 7.2.8,
// 7.2.7). Pure: time comes in as now_us, as in CANopenNode's CO_HBconsumer_process().
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::canopen {

enum class NmtCommand : std::uint8_t {
  start = 0x01,                  // -> operational
  stop = 0x02,                   // -> stopped
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};
const char* name(NmtCommand c);

// Heartbeat states (the one data byte of 0x700 + node).
enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};
const char* name(NmtState s);

CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id);  // node 0: all nodes
FrameStatus decode_nmt(const CanFrame& frame, NmtCommand& command, std::uint8_t& node_id);

CanFrame encode_sync();
CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state);
FrameStatus decode_heartbeat(const CanFrame& frame, std::uint8_t& node_id, NmtState& state);

// EMCY (0x080 + node, 8 bytes): error code 0x603F-style (CiA 301 Table 21, CiA 402 Annex),
// error register 0x1001, 5 manufacturer bytes.
struct Emergency {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::uint8_t manufacturer[5] = {};
};
CanFrame encode_emcy(const Emergency& e);
FrameStatus decode_emcy(const CanFrame& frame, Emergency& out);
// Class of an EMCY error code by its high byte(s); 0x0000 is "error reset / no error".
const char* describe_emcy(std::uint16_t error_code);

// Heartbeat consumer (object 0x1016 semantics): a node is monitored from its first
// heartbeat on; silent for longer than the consumer time -> `lost`. A boot-up message from a
// monitored node (it reset) is reported too.
enum class HeartbeatEventKind : std::uint8_t { none = 0, lost = 1, rebooted = 2, left_operational = 3 };
const char* name(HeartbeatEventKind k);

struct HeartbeatEvent {
  HeartbeatEventKind kind = HeartbeatEventKind::none;
  std::uint8_t node_id = 0;
};

class HeartbeatConsumer {
 public:
  static constexpr int kMaxNodes = 64;
  // Monitors `count` nodes with one consumer time [us]. Returns false above kMaxNodes or
  // for an invalid node id.
  [[nodiscard]] bool configure(const std::uint8_t* node_ids, int count, std::uint32_t consumer_time_us);
  // Feeds one received heartbeat. Returns the event it causes (rebooted/left operational).
  HeartbeatEvent on_heartbeat(std::uint8_t node_id, NmtState state, std::uint64_t now_us);
  // Checks for timeouts; each lost node is reported once (until it is heard again).
  HeartbeatEvent process(std::uint64_t now_us);

  bool all_heard() const;                  // every node sent at least one heartbeat
  bool all_in(NmtState state) const;
  bool all_alive_in(NmtState state) const;  // every node heard and not lost is in `state`
  NmtState state_of(std::uint8_t node_id) const;
  bool heard(std::uint8_t node_id) const;

 private:
  int index_of(std::uint8_t node_id) const;
  struct Entry {
    std::uint8_t node_id = 0;
    bool heard = false;
    bool lost = false;
    NmtState state = NmtState::boot_up;
    std::uint64_t last_us = 0;
  };
  Entry nodes_[kMaxNodes] = {};
  int count_ = 0;
  std::uint32_t timeout_us_ = 0;
};

}  // namespace walkreach::canopen
