// SDO server (CiA 301 7.2.4): expedited and segmented download, block download (with the
// CRC-16 of CiA 301 7.2.4.3.17), expedited upload, abort, timeout. Pure, like CANopenNode's
// CO_SDOserver_process(): one request frame in, at most one response frame out, time
// passed in. Large objects (the table image, 0x1F50) stream into a "domain" owned by the
// object dictionary, so nothing is buffered here.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::canopen {

// SDO abort codes (CiA 301 Table 22). Names are stable.
enum class [[nodiscard]] SdoAbort : std::uint32_t {
  none = 0,
  toggle_bit = 0x05030000,
  timeout = 0x05040000,
  invalid_command = 0x05040001,
  invalid_block_size = 0x05040002,
  invalid_sequence = 0x05040003,
  crc_error = 0x05040004,
  out_of_memory = 0x05040005,
  unsupported_access = 0x06010000,
  write_only = 0x06010001,
  read_only = 0x06010002,
  no_object = 0x06020000,
  hardware_error = 0x06060000,
  length_mismatch = 0x06070010,
  length_too_high = 0x06070012,
  no_subindex = 0x06090011,
  value_range = 0x06090030,
  general_error = 0x08000000,
  cannot_store = 0x08000020,
  device_state = 0x08000022,
};
const char* name(SdoAbort a);

// CRC-16-CCITT, polynomial 0x1021, initial value 0 (the SDO block transfer CRC).
std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0);

// What the server reads and writes. Small objects (<= 4 bytes) go through read()/write();
// is_domain() objects stream through domain_*(). Return SdoAbort::none on success.
class SdoObjectDictionary {
 public:
  virtual SdoAbort read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) = 0;
  virtual SdoAbort write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) = 0;
  virtual bool is_domain(std::uint16_t index, std::uint8_t sub) = 0;
  virtual SdoAbort domain_begin(std::uint16_t index, std::uint8_t sub, std::uint32_t size) = 0;  // 0: unknown
  virtual SdoAbort domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) = 0;
  virtual SdoAbort domain_end(std::uint32_t total) = 0;
  virtual void domain_abort(SdoAbort reason) = 0;

 protected:
  ~SdoObjectDictionary() = default;  // not deleted through this interface (no heap)
};

class SdoServer {
 public:
  static constexpr std::uint8_t kBlockSize = 127;  // segments per sub-block (maximum)

  void init(std::uint8_t node_id, SdoObjectDictionary* od, std::uint32_t timeout_us = 1000000);
  // A request (0x600 + node). Returns true when `response` (0x580 + node) must be sent.
  [[nodiscard]] bool on_request(const CanFrame& request, std::uint64_t now_us, CanFrame& response);
  // Timeout supervision: true with an abort in `response` when a transfer stalled.
  [[nodiscard]] bool process(std::uint64_t now_us, CanFrame& response);
  bool busy() const { return state_ != State::idle; }
  SdoAbort last_abort() const { return last_abort_; }

 private:
  enum class State : std::uint8_t { idle, segmented, block_subblock, block_end };
  CanFrame abort(std::uint16_t index, std::uint8_t sub, SdoAbort code);
  CanFrame reply(std::uint8_t command, std::uint16_t index, std::uint8_t sub) const;
  bool block_segment(const CanFrame& request, CanFrame& response);
  bool block_end(const CanFrame& request, CanFrame& response);

  std::uint8_t node_id_ = 0;
  SdoObjectDictionary* od_ = nullptr;
  std::uint32_t timeout_us_ = 1000000;
  State state_ = State::idle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t size_ = 0;        // indicated size, 0 if none
  std::uint32_t offset_ = 0;      // bytes accepted so far (block: up to the last acked segment)
  std::uint8_t toggle_ = 0;
  std::uint8_t ack_seq_ = 0;      // last segment received in sequence in this sub-block
  bool crc_enabled_ = false;
  std::uint16_t crc_ = 0;
  bool last_segment_seen_ = false;
  std::uint8_t last_data_[7] = {};
  std::uint64_t last_activity_us_ = 0;
  SdoAbort last_abort_ = SdoAbort::none;
};

}  // namespace walkreach::canopen
