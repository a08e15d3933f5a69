#include "firmware/canopen/sdo_client.hpp"

#include <cstring>

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {
namespace {

CanFrame request(std::uint8_t node_id) {
  CanFrame f;
  f.id = kSdoRxBase + node_id;
  f.dlc = 8;
  return f;
}

}  // namespace

CanFrame sdo_expedited_write(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t bytes) {
  CanFrame f = request(node_id);
  if (bytes < 1 || bytes > 4) bytes = 4;
  f.data[0] = static_cast<std::uint8_t>(0x23 | ((4 - bytes) << 2));
  put_u16(f.data + 1, index);
  f.data[3] = sub;
  put_u32(f.data + 4, value);
  return f;
}

CanFrame sdo_upload_request(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub) {
  CanFrame f = request(node_id);
  f.data[0] = 0x40;
  put_u16(f.data + 1, index);
  f.data[3] = sub;
  return f;
}

bool sdo_decode_response(const CanFrame& r, std::uint32_t& value, SdoAbort& abort) {
  abort = SdoAbort::none;
  value = 0;
  if (r.dlc != 8) {
    abort = SdoAbort::invalid_command;
    return false;
  }
  if (r.data[0] == 0x80) {
    abort = static_cast<SdoAbort>(get_u32(r.data + 4));
    return false;
  }
  if (r.data[0] == 0x60) return true;
  if ((r.data[0] & 0xE3) == 0x43) {
    const std::uint32_t n = 4u - ((r.data[0] >> 2) & 0x03);
    for (std::uint32_t i = 0; i < n; ++i) value |= static_cast<std::uint32_t>(r.data[4 + i]) << (8 * i);
    return true;
  }
  abort = SdoAbort::invalid_command;
  return false;
}

void SdoBlockDownload::start(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                             std::uint32_t size, CanFrame& out) {
  node_id_ = node_id;
  index_ = index;
  sub_ = sub;
  data_ = data;
  size_ = size;
  acked_ = 0;
  sent_to_ = 0;
  abort_ = SdoAbort::none;
  out = request(node_id);
  out.data[0] = 0xC6;  // ccs 6, cc (CRC), s (size), cs 0
  put_u16(out.data + 1, index);
  out.data[3] = sub;
  put_u32(out.data + 4, size);
  state_ = State::initiating;
}

CanFrame SdoBlockDownload::abort(SdoAbort reason) {
  CanFrame f = request(node_id_);
  f.data[0] = 0x80;
  put_u16(f.data + 1, index_);
  f.data[3] = sub_;
  put_u32(f.data + 4, static_cast<std::uint32_t>(reason));
  state_ = State::aborted;
  abort_ = reason;
  return f;
}

int SdoBlockDownload::send_subblock(CanFrame* out, int max) {
  int n = 0;
  std::uint32_t offset = acked_;
  for (std::uint8_t seq = 1; seq <= block_size_ && n < max; ++seq) {
    CanFrame f = request(node_id_);
    const std::uint32_t left = size_ - offset;
    const std::uint32_t take = left < 7 ? left : 7;
    const bool last = offset + take >= size_;
    f.data[0] = static_cast<std::uint8_t>(seq | (last ? 0x80 : 0));
    std::memcpy(f.data + 1, data_ + offset, take);
    out[n++] = f;
    offset += take;
    if (last) break;
  }
  sent_to_ = offset;
  return n;
}

int SdoBlockDownload::on_response(const CanFrame& r, CanFrame* out, int max) {
  if (r.dlc != 8 || r.id != kSdoTxBase + node_id_) return 0;
  if (r.data[0] == 0x80) {
    state_ = State::aborted;
    abort_ = static_cast<SdoAbort>(get_u32(r.data + 4));
    return 0;
  }
  if (state_ == State::initiating) {
    if ((r.data[0] & 0xE3) != 0xA0) {
      out[0] = abort(SdoAbort::invalid_command);
      return 1;
    }
    crc_ = (r.data[0] & 0x04) != 0;
    block_size_ = r.data[4];
    if (block_size_ < 1 || block_size_ > 127) {
      out[0] = abort(SdoAbort::invalid_block_size);
      return 1;
    }
    state_ = State::sending;
    return send_subblock(out, max);
  }
  if (state_ == State::sending) {
    if (r.data[0] != 0xA2) {
      out[0] = abort(SdoAbort::invalid_command);
      return 1;
    }
    const std::uint8_t ack = r.data[1];
    // Bytes confirmed: ack segments of 7 from the previous acknowledged position.
    std::uint32_t confirmed = acked_ + 7u * ack;
    if (confirmed > size_) confirmed = size_;
    if (confirmed > sent_to_) confirmed = sent_to_;
    acked_ = confirmed;
    block_size_ = r.data[2] >= 1 && r.data[2] <= 127 ? r.data[2] : block_size_;
    if (acked_ >= size_) {
      state_ = State::ending;
      CanFrame f = request(node_id_);
      const std::uint32_t last_bytes = size_ == 0 ? 0 : ((size_ - 1) % 7) + 1;
      f.data[0] = static_cast<std::uint8_t>(0xC1 | ((7 - last_bytes) << 2));
      put_u16(f.data + 1, crc_ ? crc16_ccitt(data_, size_) : 0);
      out[0] = f;
      return 1;
    }
    return send_subblock(out, max);
  }
  if (state_ == State::ending) {
    if (r.data[0] == 0xA1) state_ = State::done;
    return 0;
  }
  return 0;
}

}  // namespace walkreach::canopen
