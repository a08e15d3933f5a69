// Shared by the A/B slot tests (table_slots_test, program_dictionary_test): a store in
// memory, small signed tables (libsodium, throwaway keys) and an SDO client talking to a
// server in the same process, into any program (the sub-index of 0x1F50/0x1F51).
#pragma once

#include <gtest/gtest.h>
#include <sodium.h>

#include <cstdint>
#include <vector>

#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/sdo_server.hpp"
#include "firmware/canopen/table_slots.hpp"

namespace walkreach::canopen::test {

struct MemoryStore final : SlotStore {
  std::vector<std::uint8_t> slot[2];
  SlotState state;
  int commits = 0;
  bool fail = false;
  bool begin_commit(int s, const std::uint8_t* image, std::size_t size, const SlotState& next) override {
    if (fail) return false;
    slot[s].assign(image, image + size);
    state = next;
    ++commits;
    return true;
  }
  Result poll_commit() override { return Result::done; }
};

// A table whose section 1 starts with `value`; `filler` more f64 in section 2.
inline std::vector<std::uint8_t> make_table(std::uint64_t model_hash, double value,
                                            tables::TableKind kind = tables::TableKind::primitives, int filler = 0) {
  std::vector<std::uint8_t> buffer(4096 + 8 * static_cast<std::size_t>(filler));
  tables::TableWriter w(buffer.data(), buffer.size());
  const double values[4] = {value, 2.0, 3.0, 4.0};
  EXPECT_EQ(w.add_f64(1, values, 4), tables::TableStatus::ok);
  if (filler > 0) {
    const std::vector<double> more(static_cast<std::size_t>(filler), 0.5);
    EXPECT_EQ(w.add_f64(2, more.data(), static_cast<std::uint32_t>(filler)), tables::TableStatus::ok);
  }
  std::size_t size = 0;
  EXPECT_EQ(w.finish(kind, 1, model_hash, "test", size), tables::TableStatus::ok);
  buffer.resize(size);
  return buffer;
}

inline std::vector<std::uint8_t> sign(std::vector<std::uint8_t> table, const std::uint8_t* sk) {
  std::uint8_t sig[64];
  crypto_sign_detached(sig, nullptr, table.data(), table.size(), sk);
  table.insert(table.end(), sig, sig + 64);
  return table;
}

// Block download of `image` into 0x1F50:program through `server`, stopping after
// `cut_after` frames if >= 0 (the cable pulled).
inline SdoBlockDownload::State sdo_download(SdoServer& server, std::uint8_t node, std::uint8_t program,
                                            const std::vector<std::uint8_t>& image, int cut_after = -1) {
  SdoBlockDownload client;
  CanFrame first;
  client.start(node, x1f50_program_data, program, image.data(), static_cast<std::uint32_t>(image.size()), first);
  std::vector<CanFrame> to_server = {first};
  int sent = 0;
  while (!to_server.empty()) {
    std::vector<CanFrame> replies;
    for (const CanFrame& f : to_server) {
      if (cut_after >= 0 && sent++ >= cut_after) return client.state();
      CanFrame r;
      if (server.on_request(f, 0, r)) replies.push_back(r);
    }
    to_server.clear();
    for (const CanFrame& r : replies) {
      CanFrame out[128];
      const int n = client.on_response(r, out, 128);
      to_server.insert(to_server.end(), out, out + n);
    }
  }
  return client.state();
}

// 0x1F51:program = value (1 verify and activate, 3 clear); the server's abort code, none if taken.
inline SdoAbort sdo_program_control(SdoServer& server, std::uint8_t node, std::uint8_t program, std::uint8_t value) {
  CanFrame r;
  EXPECT_TRUE(server.on_request(sdo_expedited_write(node, x1f51_program_control, program, value, 1), 0, r));
  std::uint32_t v;
  SdoAbort abort;
  const bool confirmed = sdo_decode_response(r, v, abort);
  EXPECT_EQ(confirmed, abort == SdoAbort::none);
  return abort;
}

// An expedited upload of index:sub; the abort code, none with `value` set if answered.
inline SdoAbort sdo_read_u32(SdoServer& server, std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t& value) {
  CanFrame r;
  EXPECT_TRUE(server.on_request(sdo_upload_request(node, index, sub), 0, r));
  SdoAbort abort = SdoAbort::none;
  value = 0;
  const bool answered = sdo_decode_response(r, value, abort);
  EXPECT_EQ(answered, abort == SdoAbort::none);
  return abort;
}

// The stored state of one image of `size` bytes in slot A, generation 1, active.
inline SlotState slot_a_state(std::size_t size) {
  SlotState state;
  state.active = 0;
  state.generation[0] = 1;
  state.size[0] = static_cast<std::uint32_t>(size);
  return state;
}

// Runs verification and persistence of `slots` to their end.
inline void finish_verification(TableSlots& slots) {
  for (int i = 0; i < 1000 && (slots.status() == FlashStatus::verifying || slots.status() == FlashStatus::persisting); ++i)
    slots.process();
}

}  // namespace walkreach::canopen::test
