// Zero heap allocations in the CAN protocol path: 10,000 ticks of the controller node
// under a goal flood, SDO block downloads of signed tables into the A/B slots with
// Ed25519 verification, and the CiA 402 / PDO codecs (README "Firmware rules,
// enforced"). Interposes malloc and operator new (hal/linux/heap_counter.cpp).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "firmware/canopen/cia402.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/controller_node.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::canopen {
namespace {

struct NullStore final : SlotStore {
  bool begin_commit(int, const std::uint8_t*, std::size_t, const SlotState&) override { return true; }
  Result poll_commit() override { return Result::done; }
};

std::uint8_t g_a[capacity::kMaxFlashImageBytes], g_b[capacity::kMaxFlashImageBytes];
std::uint8_t g_image[8192];
CanFrame g_out[128];

TEST(CanAllocations, protocol_path_allocates_nothing) {
  // A table image with a (wrong) signature: verification runs to the end and refuses it.
  tables::TableWriter w(g_image, sizeof g_image);
  double values[64] = {};
  ASSERT_EQ(w.add_f64(1, values, 64), tables::TableStatus::ok);
  std::size_t size = 0;
  ASSERT_EQ(w.finish(tables::TableKind::primitives, 1, 7, "alloc", size), tables::TableStatus::ok);
  // RFC 8032 test 1's key and signature: valid points and S < L, so verification runs the
  // whole way (hash, double scalar multiplication) before it refuses this message.
  const std::uint8_t rfc_sig[64] = {
      0xe5, 0x56, 0x43, 0x00, 0xc3, 0x60, 0xac, 0x72, 0x90, 0x86, 0xe2, 0xcc, 0x80, 0x6e, 0x82, 0x8a,
      0x84, 0x87, 0x7f, 0x1e, 0xb8, 0xe5, 0xd9, 0x74, 0xd8, 0x73, 0xe0, 0x65, 0x22, 0x49, 0x01, 0x55,
      0x5f, 0xb8, 0x82, 0x15, 0x90, 0xa3, 0x3b, 0xac, 0xc6, 0x1e, 0x39, 0x70, 0x1c, 0xf9, 0xb4, 0x6b,
      0xd2, 0x5b, 0xf5, 0xf0, 0x59, 0x5b, 0xbe, 0x24, 0x65, 0x51, 0x41, 0x43, 0x8e, 0x7a, 0x10, 0x0b};
  std::memcpy(g_image + size, rfc_sig, 64);
  const std::uint32_t image_size = static_cast<std::uint32_t>(size + 64);
  static NullStore store;
  static TableSlots slots;
  static SdoServer server;
  static ControllerNode node;
  const std::uint8_t key[32] = {0xd7, 0x5a, 0x98, 0x01, 0x82, 0xb1, 0x0a, 0xb7, 0xd5, 0x4b, 0xfe,
                                0xd3, 0xc9, 0x64, 0x07, 0x3a, 0x0e, 0xe1, 0x72, 0xf3, 0xda, 0xa6,
                                0x23, 0x25, 0xaf, 0x02, 0x1a, 0x68, 0xf7, 0x07, 0x51, 0x1a};
  ASSERT_EQ(slots.init(SlotBuffers{{g_a, g_b}, sizeof g_a}, tables::TableKind::primitives, key, 7, &store),
            FlashStatus::idle);
  server.init(kControllerNodeId, &slots);
  node.configure({}, 0);

  linux_support::HeapCounter::begin();
  std::uint64_t now = 0;
  int refused = 0, failed_calls = 0;  // statuses counted here, checked after the counted loop
  for (int tick = 0; tick < 10000; ++tick, now += 5000) {
    // a goal flood frame and a drive feedback frame per tick
    hal::Goal g{2.0, 0.0, 0.2, static_cast<std::uint16_t>(tick)};
    CanFrame f;
    if (encode_goal(g, f) != FrameStatus::ok) ++failed_calls;
    (void)node.on_frame(f, now);
    std::uint8_t id;
    DriveFeedback fb;
    (void)decode_tpdo1(encode_tpdo1(3, DriveFeedback{0x0627, tick, 5}), id, fb);
    (void)master_step(decode_statusword(fb.x6041_statusword), Cia402Goal::operation_enabled, false, 0x000F);
    (void)node.process(now, {}, {}, {}, g_out, 8);
    // every 1000 ticks: flash the image by block transfer and ask for activation
    if (tick % 1000 == 0) {
      SdoBlockDownload client;
      CanFrame first;
      client.start(kControllerNodeId, x1f50_program_data, 1, g_image, image_size, first);
      CanFrame pending[128];
      pending[0] = first;
      int n = 1;
      while (n > 0) {
        int next = 0;
        CanFrame replies[4];
        int r = 0;
        for (int i = 0; i < n; ++i)
          if (server.on_request(pending[i], now, replies[r]) && r < 3) ++r;
        for (int i = 0; i < r; ++i) next += client.on_response(replies[i], g_out + next, 128 - next);
        std::memcpy(pending, g_out, sizeof(CanFrame) * static_cast<std::size_t>(next));
        n = next;
      }
      CanFrame reply;
      if (!server.on_request(sdo_expedited_write(kControllerNodeId, x1f51_program_control, 1, 1, 1), now, reply))
        ++failed_calls;
    }
    slots.process();
    if (slots.status() == FlashStatus::signature_invalid) {
      ++refused;
      if (slots.write(x1f51_program_control, 1, reinterpret_cast<const std::uint8_t*>("\3"), 1) != SdoAbort::none)
        ++failed_calls;
    }
  }
  const std::uint64_t allocations = linux_support::HeapCounter::end();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(refused, 10);  // every flash went through verification
  EXPECT_EQ(failed_calls, 0);
}

}  // namespace
}  // namespace walkreach::canopen
