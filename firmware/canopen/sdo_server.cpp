#include "firmware/canopen/sdo_server.hpp"

#include <cstring>

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {

const char* name(SdoAbort a) {
  switch (a) {
    case SdoAbort::none: return "none";
    case SdoAbort::toggle_bit: return "toggle_bit";
    case SdoAbort::timeout: return "timeout";
    case SdoAbort::invalid_command: return "invalid_command";
    case SdoAbort::invalid_block_size: return "invalid_block_size";
    case SdoAbort::invalid_sequence: return "invalid_sequence";
    case SdoAbort::crc_error: return "crc_error";
    case SdoAbort::out_of_memory: return "out_of_memory";
    case SdoAbort::unsupported_access: return "unsupported_access";
    case SdoAbort::write_only: return "write_only";
    case SdoAbort::read_only: return "read_only";
    case SdoAbort::no_object: return "no_object";
    case SdoAbort::hardware_error: return "hardware_error";
    case SdoAbort::length_mismatch: return "length_mismatch";
    case SdoAbort::length_too_high: return "length_too_high";
    case SdoAbort::no_subindex: return "no_subindex";
    case SdoAbort::value_range: return "value_range";
    case SdoAbort::general_error: return "general_error";
    case SdoAbort::cannot_store: return "cannot_store";
    case SdoAbort::device_state: return "device_state";
  }
  return "unknown";
}

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(data[i]) << 8));
    for (int k = 0; k < 8; ++k)
      crc = static_cast<std::uint16_t>((crc & 0x8000u) ? ((crc << 1) ^ 0x1021u) : (crc << 1));
  }
  return crc;
}

void SdoServer::init(std::uint8_t node_id, SdoObjectDictionary* od, std::uint32_t timeout_us) {
  node_id_ = node_id;
  od_ = od;
  timeout_us_ = timeout_us;
  state_ = State::idle;
}

CanFrame SdoServer::reply(std::uint8_t command, std::uint16_t index, std::uint8_t sub) const {
  CanFrame f;
  f.id = kSdoTxBase + node_id_;
  f.dlc = 8;
  f.data[0] = command;
  put_u16(f.data + 1, index);
  f.data[3] = sub;
  return f;
}

CanFrame SdoServer::abort(std::uint16_t index, std::uint8_t sub, SdoAbort code) {
  if (state_ != State::idle && od_ != nullptr) od_->domain_abort(code);
  state_ = State::idle;
  last_abort_ = code;
  CanFrame f = reply(0x80, index, sub);
  put_u32(f.data + 4, static_cast<std::uint32_t>(code));
  return f;
}

bool SdoServer::process(std::uint64_t now_us, CanFrame& response) {
  if (state_ == State::idle || now_us < last_activity_us_ || now_us - last_activity_us_ <= timeout_us_) return false;
  response = abort(index_, sub_, SdoAbort::timeout);
  return true;
}

bool SdoServer::block_segment(const CanFrame& r, CanFrame& response) {
  const std::uint8_t seq = r.data[0] & 0x7F;
  const bool last = (r.data[0] & 0x80) != 0;
  if (seq == ack_seq_ + 1 && !last_segment_seen_) {
    ack_seq_ = seq;
    if (last) {
      last_segment_seen_ = true;  // its valid length is known only from the end frame
      std::memcpy(last_data_, r.data + 1, 7);
    } else {
      if (size_ != 0 && offset_ + 7 > size_) {
        response = abort(index_, sub_, SdoAbort::length_mismatch);
        return true;
      }
      const SdoAbort a = od_->domain_write(offset_, r.data + 1, 7);
      if (a != SdoAbort::none) {
        response = abort(index_, sub_, a);
        return true;
      }
      if (crc_enabled_) crc_ = crc16_ccitt(r.data + 1, 7, crc_);
      offset_ += 7;
    }
  }
  // Out-of-sequence segments are ignored; the confirmation tells the client where to resume.
  if (seq == kBlockSize || last) {
    response = reply(0xA2, 0, 0);
    response.data[1] = ack_seq_;
    response.data[2] = kBlockSize;
    response.data[3] = 0;
    if (last_segment_seen_) state_ = State::block_end;
    ack_seq_ = 0;
    return true;
  }
  return false;
}

bool SdoServer::block_end(const CanFrame& r, CanFrame& response) {
  if ((r.data[0] & 0xE3) != 0xC1) {
    response = abort(index_, sub_, SdoAbort::invalid_command);
    return true;
  }
  const std::uint8_t unused = (r.data[0] >> 2) & 0x07;  // bytes of the last segment without data
  const std::uint32_t last_bytes = 7u - unused;
  const std::uint32_t total = offset_ + last_bytes;
  if (size_ != 0 && total != size_) {
    response = abort(index_, sub_, SdoAbort::length_mismatch);
    return true;
  }
  if (last_bytes > 0) {
    const SdoAbort a = od_->domain_write(offset_, last_data_, last_bytes);
    if (a != SdoAbort::none) {
      response = abort(index_, sub_, a);
      return true;
    }
    if (crc_enabled_) crc_ = crc16_ccitt(last_data_, last_bytes, crc_);
  }
  if (crc_enabled_ && crc_ != get_u16(r.data + 1)) {
    response = abort(index_, sub_, SdoAbort::crc_error);
    return true;
  }
  const SdoAbort a = od_->domain_end(total);
  if (a != SdoAbort::none) {
    response = abort(index_, sub_, a);
    return true;
  }
  state_ = State::idle;
  response = reply(0xA1, 0, 0);
  return true;
}

bool SdoServer::on_request(const CanFrame& r, std::uint64_t now_us, CanFrame& response) {
  if (od_ == nullptr || r.extended || r.remote || r.id != kSdoRxBase + node_id_) return false;
  if (r.dlc != 8) {
    response = abort(index_, sub_, SdoAbort::invalid_command);
    return true;
  }
  last_activity_us_ = now_us;
  const std::uint8_t cmd = r.data[0];
  if (state_ == State::block_subblock) {
    if (cmd == 0x80) {  // abort from the client (a segment has seqno >= 1)
      od_->domain_abort(static_cast<SdoAbort>(get_u32(r.data + 4)));
      state_ = State::idle;
      return false;
    }
    return block_segment(r, response);
  }
  const std::uint8_t ccs = cmd >> 5;
  if (ccs == 4) {  // abort transfer
    if (state_ != State::idle) od_->domain_abort(static_cast<SdoAbort>(get_u32(r.data + 4)));
    state_ = State::idle;
    return false;
  }
  if (state_ == State::block_end) return block_end(r, response);
  if (state_ == State::segmented) {
    if (ccs != 0) {
      response = abort(index_, sub_, SdoAbort::invalid_command);
      return true;
    }
    const std::uint8_t toggle = (cmd >> 4) & 1;
    if (toggle != toggle_) {
      response = abort(index_, sub_, SdoAbort::toggle_bit);
      return true;
    }
    const std::uint32_t n = 7u - ((cmd >> 1) & 0x07);
    if (size_ != 0 && offset_ + n > size_) {
      response = abort(index_, sub_, SdoAbort::length_mismatch);
      return true;
    }
    SdoAbort a = od_->domain_write(offset_, r.data + 1, n);
    if (a != SdoAbort::none) {
      response = abort(index_, sub_, a);
      return true;
    }
    offset_ += n;
    if (cmd & 0x01) {  // last segment
      if (size_ != 0 && offset_ != size_) {
        response = abort(index_, sub_, SdoAbort::length_mismatch);
        return true;
      }
      a = od_->domain_end(offset_);
      if (a != SdoAbort::none) {
        response = abort(index_, sub_, a);
        return true;
      }
      state_ = State::idle;
    }
    response = reply(static_cast<std::uint8_t>(0x20 | (toggle << 4)), 0, 0);
    toggle_ ^= 1;
    return true;
  }

  // Idle: a new request.
  const std::uint16_t index = get_u16(r.data + 1);
  const std::uint8_t sub = r.data[3];
  index_ = index;
  sub_ = sub;
  if (ccs == 1) {  // initiate download
    const bool expedited = (cmd & 0x02) != 0;
    const bool sized = (cmd & 0x01) != 0;
    if (expedited) {
      const std::uint32_t n = sized ? 4u - ((cmd >> 2) & 0x03) : 4u;
      SdoAbort a;
      if (od_->is_domain(index, sub)) {
        a = od_->domain_begin(index, sub, n);
        if (a == SdoAbort::none) a = od_->domain_write(0, r.data + 4, n);
        if (a == SdoAbort::none) a = od_->domain_end(n);
        else od_->domain_abort(a);
      } else {
        a = od_->write(index, sub, r.data + 4, n);
      }
      if (a != SdoAbort::none) {
        response = abort(index, sub, a);
        return true;
      }
      response = reply(0x60, index, sub);
      return true;
    }
    if (!od_->is_domain(index, sub)) {
      response = abort(index, sub, SdoAbort::length_too_high);
      return true;
    }
    size_ = sized ? get_u32(r.data + 4) : 0;
    const SdoAbort a = od_->domain_begin(index, sub, size_);
    if (a != SdoAbort::none) {
      response = abort(index, sub, a);
      return true;
    }
    state_ = State::segmented;
    offset_ = 0;
    toggle_ = 0;
    response = reply(0x60, index, sub);
    return true;
  }
  if (ccs == 6) {  // block download
    if ((cmd & 0x01) != 0) {  // cs = 1 (end) without a transfer
      response = abort(index, sub, SdoAbort::invalid_command);
      return true;
    }
    if (!od_->is_domain(index, sub)) {
      response = abort(index, sub, SdoAbort::unsupported_access);
      return true;
    }
    crc_enabled_ = (cmd & 0x04) != 0;
    size_ = (cmd & 0x02) ? get_u32(r.data + 4) : 0;
    const SdoAbort a = od_->domain_begin(index, sub, size_);
    if (a != SdoAbort::none) {
      response = abort(index, sub, a);
      return true;
    }
    state_ = State::block_subblock;
    offset_ = 0;
    ack_seq_ = 0;
    crc_ = 0;
    last_segment_seen_ = false;
    response = reply(0xA4, index, sub);  // scs 5, server CRC support
    response.data[4] = kBlockSize;
    return true;
  }
  if (ccs == 2) {  // initiate upload: expedited only (objects <= 4 bytes)
    std::uint8_t data[4] = {};
    std::uint32_t n = 4;
    const SdoAbort a = od_->read(index, sub, data, n);
    if (a != SdoAbort::none) {
      response = abort(index, sub, a);
      return true;
    }
    if (n == 0 || n > 4) {
      response = abort(index, sub, SdoAbort::unsupported_access);
      return true;
    }
    response = reply(static_cast<std::uint8_t>(0x43 | ((4 - n) << 2)), index, sub);
    std::memcpy(response.data + 4, data, n);
    return true;
  }
  response = abort(index, sub, SdoAbort::invalid_command);
  return true;
}

}  // namespace walkreach::canopen
