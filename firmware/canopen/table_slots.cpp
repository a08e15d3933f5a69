#include "firmware/canopen/table_slots.hpp"

#include <cstring>

namespace walkreach::canopen {

const char* name(FlashStatus s) {
  switch (s) {
    case FlashStatus::idle: return "idle";
    case FlashStatus::receiving: return "receiving";
    case FlashStatus::received: return "received";
    case FlashStatus::verifying: return "verifying";
    case FlashStatus::persisting: return "persisting";
    case FlashStatus::activated: return "activated";
    case FlashStatus::transfer_aborted: return "transfer_aborted";
    case FlashStatus::size_mismatch: return "size_mismatch";
    case FlashStatus::table_invalid: return "table_invalid";
    case FlashStatus::model_mismatch: return "model_mismatch";
    case FlashStatus::signature_invalid: return "signature_invalid";
    case FlashStatus::persist_failed: return "persist_failed";
    case FlashStatus::busy: return "busy";
    case FlashStatus::nothing_to_activate: return "nothing_to_activate";
    case FlashStatus::kind_mismatch: return "kind_mismatch";
    case FlashStatus::key_refused: return "key_refused";
    case FlashStatus::content_refused: return "content_refused";
  }
  return "unknown";
}

FlashStatus TableSlots::init(const SlotBuffers& buffers, tables::TableKind kind, const std::uint8_t public_key[32],
                             std::uint64_t model_hash, SlotStore* store) {
  buffers_ = buffers;
  kind_ = kind;
  std::memcpy(public_key_, public_key, 32);
  key_status_ = check_public_key(public_key_);
  model_hash_ = model_hash;
  store_ = store;
  state_ = SlotState{};
  status_ = key_status_ == PointStatus::ok ? FlashStatus::idle : FlashStatus::key_refused;
  detail_ = tables::TableStatus::ok;
  received_ = 0;
  return status_;
}

void TableSlots::set(FlashStatus s, tables::TableStatus detail) {
  status_ = s;
  detail_ = detail;
  ++events_;
}

FlashStatus TableSlots::check_image(const std::uint8_t* image, std::size_t size, tables::TableStatus& detail,
                                    std::size_t& table_size) {
  detail = tables::TableStatus::ok;
  if (size < tables::kHeaderBytes + tables::kCrcBytes + kEd25519SignatureBytes) return FlashStatus::size_mismatch;
  if (kind_ == tables::TableKind::any) {  // a slot pair without a kind holds nothing
    detail = tables::TableStatus::wrong_kind;
    return FlashStatus::kind_mismatch;
  }
  tables::TableExpectation expected;
  expected.kind = kind_;
  expected.check_model_hash = kind_ != tables::TableKind::model || model_hash_ != 0;
  expected.model_hash = model_hash_;
  detail = candidate_.parse(image, size - kEd25519SignatureBytes, expected);
  // Shorter than the table it declares plus a signature: an unsigned or cut image.
  if (detail == tables::TableStatus::truncated) return FlashStatus::size_mismatch;
  if (detail == tables::TableStatus::wrong_kind) return FlashStatus::kind_mismatch;
  if (detail == tables::TableStatus::model_hash_mismatch) return FlashStatus::model_mismatch;
  if (detail != tables::TableStatus::ok) return FlashStatus::table_invalid;
  table_size = candidate_.header().total_size;
  if (table_size + kEd25519SignatureBytes != size) return FlashStatus::size_mismatch;
  return FlashStatus::verifying;
}

FlashStatus TableSlots::restore(const SlotState& state) {
  state_ = state;
  if (key_status_ != PointStatus::ok) {  // no signature can be trusted: nothing becomes active
    state_.active = -1;
    set(FlashStatus::key_refused);
    return status_;
  }
  // The recorded active slot first; without a valid record, the newer generation first.
  int first = state.active;
  if (first != 0 && first != 1) first = state.generation[1] > state.generation[0] ? 1 : 0;
  const int order[2] = {first, 1 - first};
  for (int k = 0; k < 2; ++k) {
    const int slot = order[k];
    if (slot < 0 || slot > 1 || state.size[slot] == 0 || state.size[slot] > buffers_.capacity) continue;
    tables::TableStatus detail;
    std::size_t table_size = 0;
    if (check_image(buffers_.image[slot], state.size[slot], detail, table_size) != FlashStatus::verifying) continue;
    verifier_.begin(public_key_, buffers_.image[slot] + table_size, buffers_.image[slot], table_size);
    if (verifier_.run() != VerifyStatus::valid) continue;
    if (check_ != nullptr && !check_(buffers_.image[slot], candidate_, check_context_)) continue;
    view_ = candidate_;
    state_.active = static_cast<std::int8_t>(slot);
    set(FlashStatus::activated);
    return status_;
  }
  state_.active = -1;
  set(FlashStatus::idle);
  return status_;
}

std::uint32_t TableSlots::active_crc() const {
  if (state_.active < 0) return 0;
  const std::uint8_t* image = buffers_.image[state_.active];
  const std::uint32_t size = view_.header().total_size;
  std::uint32_t crc = 0;
  std::memcpy(&crc, image + size - tables::kCrcBytes, 4);
  return crc;
}

void TableSlots::process() {
  if (status_ == FlashStatus::verifying) {
    const VerifyStatus v = verifier_.step();
    if (v == VerifyStatus::pending) return;
    if (v != VerifyStatus::valid) {  // VerifyStatus says which check refused it
      state_.size[inactive()] = 0;
      return set(FlashStatus::signature_invalid);
    }
    if (check_ != nullptr && !check_(buffers_.image[inactive()], candidate_, check_context_)) {
      state_.size[inactive()] = 0;
      return set(FlashStatus::content_refused);
    }
    // Verified: persist the slot and the new A/B state before switching.
    const int slot = inactive();
    SlotState next = state_;
    next.size[slot] = received_;
    next.generation[slot] = (state_.active >= 0 ? state_.generation[state_.active] : 0) + 1;
    next.active = static_cast<std::int8_t>(slot);
    if (store_ == nullptr || !store_->begin_commit(slot, buffers_.image[slot], received_, next))
      return set(FlashStatus::persist_failed);
    set(FlashStatus::persisting);
    return;
  }
  if (status_ == FlashStatus::persisting) {
    const SlotStore::Result r = store_->poll_commit();
    if (r == SlotStore::Result::pending) return;
    if (r == SlotStore::Result::failed) return set(FlashStatus::persist_failed);
    const int slot = inactive();
    state_.size[slot] = received_;
    state_.generation[slot] = (state_.active >= 0 ? state_.generation[state_.active] : 0) + 1;
    view_ = candidate_;  // candidate_ views the slot's buffer: the swap is this assignment
    state_.active = static_cast<std::int8_t>(slot);
    received_ = 0;
    set(FlashStatus::activated);
  }
}

bool TableSlots::is_domain(std::uint16_t index, std::uint8_t sub) {
  return index == x1f50_program_data && sub == program() && sub != 0;
}

SdoAbort TableSlots::domain_begin(std::uint16_t index, std::uint8_t sub, std::uint32_t size) {
  if (!is_domain(index, sub)) return SdoAbort::no_object;
  if (status_ == FlashStatus::verifying || status_ == FlashStatus::persisting) {
    set(FlashStatus::busy);
    return SdoAbort::device_state;
  }
  if (size > buffers_.capacity || size > capacity::kMaxFlashImageBytes) {
    set(FlashStatus::size_mismatch);
    return SdoAbort::out_of_memory;
  }
  state_.size[inactive()] = 0;  // the inactive slot is being overwritten
  received_ = 0;
  set(FlashStatus::receiving);
  return SdoAbort::none;
}

SdoAbort TableSlots::domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) {
  if (status_ != FlashStatus::receiving) return SdoAbort::device_state;
  if (offset > buffers_.capacity || size > buffers_.capacity - offset ||
      offset + size > capacity::kMaxFlashImageBytes)
    return SdoAbort::out_of_memory;
  std::memcpy(buffers_.image[inactive()] + offset, data, size);
  if (offset + size > received_) received_ = offset + size;
  return SdoAbort::none;
}

SdoAbort TableSlots::domain_end(std::uint32_t total) {
  if (status_ != FlashStatus::receiving) return SdoAbort::device_state;
  received_ = total;
  set(FlashStatus::received);
  return SdoAbort::none;
}

void TableSlots::domain_abort(SdoAbort reason) {
  (void)reason;
  if (status_ != FlashStatus::receiving) return;
  received_ = 0;
  state_.size[inactive()] = 0;
  set(FlashStatus::transfer_aborted);
}

SdoAbort TableSlots::write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) {
  if (index == x1f51_program_control) {
    if (sub != program() || sub == 0) return SdoAbort::no_subindex;
    if (size != 1) return SdoAbort::length_mismatch;
    if (data[0] == 3) {  // clear the inactive slot
      if (busy()) return SdoAbort::device_state;
      state_.size[inactive()] = 0;
      received_ = 0;
      set(FlashStatus::idle);
      return SdoAbort::none;
    }
    if (data[0] != 1) return SdoAbort::value_range;
    if (status_ != FlashStatus::received) {
      if (!busy()) set(FlashStatus::nothing_to_activate);
      return SdoAbort::device_state;
    }
    if (key_status_ != PointStatus::ok) {
      state_.size[inactive()] = 0;
      set(FlashStatus::key_refused);
      return SdoAbort::none;  // taken; the FLASH frame and 0x1F57 say why it failed
    }
    tables::TableStatus detail;
    std::size_t table_size = 0;
    const FlashStatus s = check_image(buffers_.image[inactive()], received_, detail, table_size);
    if (s != FlashStatus::verifying) {
      state_.size[inactive()] = 0;
      set(s, detail);
      return SdoAbort::none;  // the command was taken; the FLASH frame and 0x1F57 say why it failed
    }
    table_size_ = table_size;
    verifier_.begin(public_key_, buffers_.image[inactive()] + table_size, buffers_.image[inactive()], table_size);
    set(FlashStatus::verifying);
    return SdoAbort::none;
  }
  if (index == x1f50_program_data) return SdoAbort::length_too_high;
  if (index == x1f56_program_identification || index == x1f57_flash_status || index == 0x1000)
    return SdoAbort::read_only;
  return SdoAbort::no_object;
}

SdoAbort TableSlots::read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) {
  std::uint32_t value = 0;
  if (index == 0x1000 && sub == 0) {
    value = 0;  // device type: no CiA device profile
  } else if (sub != program() || sub == 0) {
    return is_program_object(index) ? SdoAbort::no_subindex : SdoAbort::no_object;
  } else if (index == x1f51_program_control) {
    data[0] = state_.active >= 0 ? 1 : 0;
    size = 1;
    return SdoAbort::none;
  } else if (index == x1f56_program_identification) {
    value = active_crc();
  } else if (index == x1f57_flash_status) {
    value = static_cast<std::uint32_t>(status_) | (static_cast<std::uint32_t>(detail_) << 8) |
            (static_cast<std::uint32_t>(static_cast<std::uint8_t>(state_.active)) << 16) |
            ((active_generation() & 0xFFu) << 24);
  } else if (index == x1f50_program_data) {
    return SdoAbort::write_only;
  } else {
    return SdoAbort::no_object;
  }
  put_u32(data, value);
  size = 4;
  return SdoAbort::none;
}

}  // namespace walkreach::canopen
