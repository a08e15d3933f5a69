// SDO client side of a block download (CiA 301 7.2.4.3.9-17) and expedited transfers:
// what `walkreach flash` and the test tools speak to the controller's SDO server. Pure: the
// caller moves frames and passes time; no heap (the data stays the caller's).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/canopen/can_frame.hpp"
#include "firmware/canopen/sdo_server.hpp"

namespace walkreach::canopen {

CanFrame sdo_expedited_write(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t bytes);
CanFrame sdo_upload_request(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub);
// Decodes a server response: true for a download confirmation / expedited upload (value
// set), false with `abort` set for an abort frame or anything unexpected.
[[nodiscard]] bool sdo_decode_response(const CanFrame& response, std::uint32_t& value, SdoAbort& abort);

class SdoBlockDownload {
 public:
  enum class State : std::uint8_t { idle, initiating, sending, ending, done, aborted };

  // First frame (initiate block download, size indicated, CRC supported) in `out`.
  void start(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
             std::uint32_t size, CanFrame& out);
  // Feeds a server frame (0x580 + node). Writes up to `max` frames to send into out; returns
  // how many. A sub-block is sent whole: max must be >= 127.
  int on_response(const CanFrame& response, CanFrame* out, int max);
  // Stops the transfer with an abort frame (e.g. on a timeout or when cut off on purpose).
  CanFrame abort(SdoAbort reason);

  State state() const { return state_; }
  SdoAbort abort_code() const { return abort_; }
  std::uint32_t acknowledged() const { return acked_; }  // bytes the server confirmed
  std::uint32_t size() const { return size_; }

 private:
  int send_subblock(CanFrame* out, int max);
  std::uint8_t node_id_ = 0;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  const std::uint8_t* data_ = nullptr;
  std::uint32_t size_ = 0;
  std::uint32_t acked_ = 0;   // bytes confirmed by the server
  std::uint32_t sent_to_ = 0; // bytes covered by the segments of the sub-block in flight
  std::uint8_t block_size_ = 127;
  bool crc_ = false;
  State state_ = State::idle;
  SdoAbort abort_ = SdoAbort::none;
};

}  // namespace walkreach::canopen
