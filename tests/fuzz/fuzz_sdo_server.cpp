// libFuzzer target: the SDO server with the controller's two A/B slot pairs behind it (the
// primitive table, program 1, and the model table, program 2, routed by ProgramDictionary)
// must survive any request sequence: no crash, no write outside the slot buffers (ASan),
// and never an active table that did not pass verification (nothing may ever become
// active: the fuzzer cannot sign).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/program_dictionary.hpp"
#include "firmware/canopen/sdo_server.hpp"
#include "firmware/canopen/table_slots.hpp"

using namespace walkreach;
using namespace walkreach::canopen;

namespace {
struct NullStore final : SlotStore {
  bool begin_commit(int, const std::uint8_t*, std::size_t, const SlotState&) override { return true; }
  Result poll_commit() override { return Result::done; }
};
std::uint8_t g_a[capacity::kMaxFlashImageBytes];
std::uint8_t g_b[capacity::kMaxFlashImageBytes];
std::uint8_t g_model_a[capacity::kMaxFlashImageBytes];
std::uint8_t g_model_b[capacity::kMaxFlashImageBytes];
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static NullStore store;
  static TableSlots slots, model_slots;
  static ProgramDictionary programs;
  static SdoServer server;
  // RFC 8032 7.1 TEST 1's public key: a valid point of large order, accepted by
  // check_public_key, so flashed images run the whole verification. Its secret is public,
  // but the fuzzer cannot compute an Ed25519 signature of a table it builds (the one
  // published signature under it is of the empty message, which is no table).
  static const std::uint8_t key[32] = {0xd7, 0x5a, 0x98, 0x01, 0x82, 0xb1, 0x0a, 0xb7, 0xd5, 0x4b, 0xfe,
                                       0xd3, 0xc9, 0x64, 0x07, 0x3a, 0x0e, 0xe1, 0x72, 0xf3, 0xda, 0xa6,
                                       0x23, 0x25, 0xaf, 0x02, 0x1a, 0x68, 0xf7, 0x07, 0x51, 0x1a};
  // init() checks the key (field exponentiations): once; each input starts from a copy.
  static TableSlots fresh, fresh_model;
  static const bool ready =
      fresh.init(SlotBuffers{{g_a, g_b}, sizeof g_a}, tables::TableKind::primitives, key, 0, &store) == FlashStatus::idle &&
      fresh_model.init(SlotBuffers{{g_model_a, g_model_b}, sizeof g_model_a}, tables::TableKind::model, key, 0, &store) ==
          FlashStatus::idle;
  if (!ready) std::abort();
  slots = fresh;
  model_slots = fresh_model;
  programs = ProgramDictionary{};
  if (!programs.add(&slots) || !programs.add(&model_slots)) std::abort();
  server.init(kControllerNodeId, &programs, 1000000);
  std::uint64_t now = 0;
  // Each 10 bytes: time step (1), dlc (1), data (8). Block segments are generated when the
  // first byte is 0xFE, to reach deep into block transfers.
  for (std::size_t at = 0; at + 10 <= size; at += 10) {
    now += data[at] * 5000u;
    CanFrame f;
    f.id = kControllerSdoRx;
    f.dlc = data[at + 1] % 9;
    std::memcpy(f.data, data + at + 2, 8);
    CanFrame response;
    const int repeat = data[at + 1] == 0xFE ? 127 : 1;
    for (int k = 0; k < repeat; ++k) {
      if (repeat > 1) f.data[0] = static_cast<std::uint8_t>((k + 1) | (k == 126 ? 0x80 : 0)), f.dlc = 8;
      if (server.on_request(f, now, response) && (response.id != kControllerSdoTx || response.dlc != 8)) std::abort();
    }
    if (server.process(now, response) && response.data[0] != 0x80) std::abort();
    for (int k = 0; k < 40; ++k) slots.process(), model_slots.process();
    if (slots.active_table() != nullptr || model_slots.active_table() != nullptr) std::abort();
  }
  return 0;
}
