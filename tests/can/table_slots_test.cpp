// A/B slots over SDO: a signed table flashed into the inactive slot becomes active only
// after CRC, model hash, capacities and the Ed25519 signature (made with libsodium, the
// host's library; throwaway keys) verified and the store committed; an interrupted
// download, a flipped byte, a wrong signature, an unsigned image, another model or another
// kind of table leave the old table active and report why; a small-order key activates
// nothing; restore() after a restart brings back the stored active slot.
#include <gtest/gtest.h>
#include <sodium.h>

#include <cstring>
#include <vector>

#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "firmware/common/checksum.hpp"
#include "tests/can/slot_fixture.hpp"

namespace walkreach::canopen {
namespace {

constexpr std::uint64_t kModel = 0x1122334455667788ull;
constexpr std::uint8_t kNode = 0x10;

using test::make_table;
using test::MemoryStore;
using test::sign;

struct Slots : ::testing::Test {
  std::vector<std::uint8_t> a = std::vector<std::uint8_t>(capacity::kMaxFlashImageBytes);
  std::vector<std::uint8_t> b = std::vector<std::uint8_t>(capacity::kMaxFlashImageBytes);
  std::uint8_t pk[32], sk[64];
  MemoryStore store;
  TableSlots slots;
  SdoServer server;

  void SetUp() override {
    ASSERT_GE(sodium_init(), 0);
    crypto_sign_keypair(pk, sk);  // throwaway test key pair
    ASSERT_EQ(slots.init(SlotBuffers{{a.data(), b.data()}, a.size()}, tables::TableKind::primitives, pk, kModel, &store),
              FlashStatus::idle);
    server.init(kNode, &slots);
  }

  // Block download into 0x1F50:1, stopping after `cut_after` frames if >= 0.
  SdoBlockDownload::State download(const std::vector<std::uint8_t>& image, int cut_after = -1) {
    return test::sdo_download(server, kNode, 1, image, cut_after);
  }
  SdoAbort command(std::uint8_t value) { return test::sdo_program_control(server, kNode, 1, value); }
  void finish_verification() { test::finish_verification(slots); }

  double active_value() const {
    tables::TableSection s;
    EXPECT_NE(slots.active_table(), nullptr);
    if (slots.active_table() == nullptr) return -1;
    EXPECT_EQ(slots.active_table()->find(1, tables::ElementType::f64, 4, s), tables::TableStatus::ok);
    return s.f64(0);
  }

  void flash_good(double value) {
    ASSERT_EQ(download(sign(make_table(kModel, value), sk)), SdoBlockDownload::State::done);
    ASSERT_EQ(slots.status(), FlashStatus::received);
    ASSERT_EQ(command(1), SdoAbort::none);
    EXPECT_EQ(slots.status(), FlashStatus::verifying);
    finish_verification();
    ASSERT_EQ(slots.status(), FlashStatus::activated);
  }
};

TEST_F(Slots, signed_table_becomes_active_in_the_inactive_slot_and_is_stored) {
  EXPECT_EQ(slots.active_table(), nullptr);
  flash_good(1.5);
  EXPECT_EQ(slots.active_slot(), 0);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
  EXPECT_EQ(store.commits, 1);
  EXPECT_EQ(store.state.active, 0);
  flash_good(2.5);
  EXPECT_EQ(slots.active_slot(), 1);  // A/B alternate
  EXPECT_DOUBLE_EQ(active_value(), 2.5);
  EXPECT_EQ(slots.active_generation(), 2u);
  const auto table = make_table(kModel, 2.5);
  std::uint32_t crc;
  std::memcpy(&crc, table.data() + table.size() - 4, 4);
  EXPECT_EQ(slots.active_crc(), crc);
  EXPECT_EQ(crc, crc32(table.data(), table.size() - 4));
}

TEST_F(Slots, interrupted_download_leaves_the_old_table_active) {
  flash_good(1.5);
  std::vector<std::uint8_t> big = sign(make_table(kModel, 9.0), sk);
  EXPECT_NE(download(big, 10), SdoBlockDownload::State::done);  // 10 of ~27 frames
  EXPECT_EQ(slots.status(), FlashStatus::receiving);
  CanFrame timeout;
  ASSERT_TRUE(server.process(5000000, timeout));  // SDO timeout: the transfer is dead
  EXPECT_EQ(slots.status(), FlashStatus::transfer_aborted);
  EXPECT_EQ(command(1), SdoAbort::device_state);  // nothing complete to activate
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
  EXPECT_EQ(slots.active_slot(), 0);
}

TEST_F(Slots, flipped_byte_is_a_crc_mismatch_and_the_old_table_stays) {
  flash_good(1.5);
  auto image = sign(make_table(kModel, 7.0), sk);
  image[100] ^= 0x01;
  ASSERT_EQ(download(image), SdoBlockDownload::State::done);
  EXPECT_EQ(command(1), SdoAbort::none);
  EXPECT_EQ(slots.status(), FlashStatus::table_invalid);
  EXPECT_EQ(slots.detail(), tables::TableStatus::crc_mismatch);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
}

TEST_F(Slots, wrong_signature_is_refused_and_the_old_table_stays) {
  flash_good(1.5);
  std::uint8_t other_pk[32], other_sk[64];
  crypto_sign_keypair(other_pk, other_sk);
  ASSERT_EQ(download(sign(make_table(kModel, 7.0), other_sk)), SdoBlockDownload::State::done);
  EXPECT_EQ(command(1), SdoAbort::none);
  finish_verification();
  EXPECT_EQ(slots.status(), FlashStatus::signature_invalid);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
  EXPECT_EQ(store.commits, 1);  // nothing stored
}

TEST_F(Slots, table_for_another_model_is_refused) {
  flash_good(1.5);
  ASSERT_EQ(download(sign(make_table(kModel + 1, 7.0), sk)), SdoBlockDownload::State::done);
  EXPECT_EQ(command(1), SdoAbort::none);
  EXPECT_EQ(slots.status(), FlashStatus::model_mismatch);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
}

TEST_F(Slots, unsigned_table_is_a_size_mismatch) {
  flash_good(1.5);
  // Shorter than header + CRC + signature, and a longer one whose last 64 bytes, taken
  // for the signature, cut the table it declares.
  for (int filler : {0, 200}) {
    const auto unsigned_table = make_table(kModel, 7.0, tables::TableKind::primitives, filler);
    ASSERT_EQ(download(unsigned_table), SdoBlockDownload::State::done);
    EXPECT_EQ(command(1), SdoAbort::none);
    EXPECT_EQ(slots.status(), FlashStatus::size_mismatch) << "filler " << filler << ": " << name(slots.status());
    EXPECT_EQ(slots.active_slot(), 0);
    EXPECT_DOUBLE_EQ(active_value(), 1.5);
  }
  EXPECT_EQ(store.commits, 1);  // nothing stored
}

TEST_F(Slots, table_of_another_kind_is_refused_and_the_old_table_stays) {
  flash_good(1.5);
  // A model table, signed with the right key, for the right model, into the primitive slot
  // pair: everything but the kind is right.
  ASSERT_EQ(download(sign(make_table(kModel, 7.0, tables::TableKind::model), sk)), SdoBlockDownload::State::done);
  EXPECT_EQ(command(1), SdoAbort::none);
  finish_verification();
  EXPECT_EQ(slots.status(), FlashStatus::kind_mismatch);
  EXPECT_EQ(slots.detail(), tables::TableStatus::wrong_kind);
  EXPECT_EQ(slots.active_slot(), 0);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
  EXPECT_EQ(store.commits, 1);
  // The same table in a slot pair that holds model tables is accepted: only the kind differed.
  std::vector<std::uint8_t> a2(capacity::kMaxFlashImageBytes), b2(capacity::kMaxFlashImageBytes);
  const auto image = sign(make_table(kModel, 7.0, tables::TableKind::model), sk);
  std::memcpy(a2.data(), image.data(), image.size());
  TableSlots model_slots;
  ASSERT_EQ(model_slots.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::model, pk, kModel, &store),
            FlashStatus::idle);
  const SlotState state = test::slot_a_state(image.size());
  EXPECT_EQ(model_slots.restore(state), FlashStatus::activated);
  // ... and restore() into the primitive pair refuses it (nothing active).
  TableSlots primitive_slots;
  ASSERT_EQ(primitive_slots.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::primitives, pk, kModel,
                                 &store),
            FlashStatus::idle);
  EXPECT_EQ(primitive_slots.restore(state), FlashStatus::idle);
  EXPECT_EQ(primitive_slots.active_table(), nullptr);
}

TEST_F(Slots, slot_pair_without_a_kind_holds_nothing) {
  TableSlots any;
  ASSERT_EQ(any.init(SlotBuffers{{a.data(), b.data()}, a.size()}, tables::TableKind::any, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(any.program(), 0);  // no program: no sub-index of 0x1F50 takes a download
  server.init(kNode, &any);
  EXPECT_EQ(download(sign(make_table(kModel, 7.0), sk)), SdoBlockDownload::State::aborted);
  EXPECT_EQ(any.status(), FlashStatus::idle);
  EXPECT_EQ(any.active_table(), nullptr);
  // and a stored table is not restored into it
  const auto image = sign(make_table(kModel, 7.0), sk);
  std::memcpy(a.data(), image.data(), image.size());
  const SlotState state = test::slot_a_state(image.size());
  EXPECT_EQ(any.restore(state), FlashStatus::idle);
  EXPECT_EQ(any.active_table(), nullptr);
}

// The key is checked at init: the identity (01 00 .. 00) and the all-zero key (a point of
// order 4) are points of small order; under them anyone can sign. Nothing activates, not
// even a table "signed" for them, nor a stored slot at restart.
TEST_F(Slots, small_order_key_is_refused_at_init_and_nothing_activates) {
  const std::uint8_t identity[32] = {1};
  const std::uint8_t zero[32] = {};
  for (const std::uint8_t* key : {identity, zero}) {
    TableSlots refused;
    EXPECT_EQ(refused.init(SlotBuffers{{a.data(), b.data()}, a.size()}, tables::TableKind::primitives, key, kModel,
                           &store),
              FlashStatus::key_refused);
    EXPECT_EQ(refused.key_status(), PointStatus::small_order);
    server.init(kNode, &refused);
    ASSERT_EQ(download(sign(make_table(kModel, 7.0), sk)), SdoBlockDownload::State::done);
    EXPECT_EQ(command(1), SdoAbort::none);
    EXPECT_EQ(refused.status(), FlashStatus::key_refused);
    EXPECT_EQ(refused.active_table(), nullptr);
  }
  server.init(kNode, &slots);
  // restore() with a stored, correctly signed table: refused too.
  const auto image = sign(make_table(kModel, 7.0), sk);
  std::memcpy(a.data(), image.data(), image.size());
  const SlotState state = test::slot_a_state(image.size());
  TableSlots good;
  ASSERT_EQ(good.init(SlotBuffers{{a.data(), b.data()}, a.size()}, tables::TableKind::primitives, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(good.restore(state), FlashStatus::activated);  // the same image under the real key
  TableSlots refused;
  EXPECT_EQ(refused.init(SlotBuffers{{a.data(), b.data()}, a.size()}, tables::TableKind::primitives, zero, kModel, &store),
            FlashStatus::key_refused);
  EXPECT_EQ(refused.restore(state), FlashStatus::key_refused);
  EXPECT_EQ(refused.active_table(), nullptr);
}

TEST_F(Slots, failed_commit_keeps_the_old_table) {
  flash_good(1.5);
  store.fail = true;
  ASSERT_EQ(download(sign(make_table(kModel, 7.0), sk)), SdoBlockDownload::State::done);
  EXPECT_EQ(command(1), SdoAbort::none);
  finish_verification();
  EXPECT_EQ(slots.status(), FlashStatus::persist_failed);
  EXPECT_DOUBLE_EQ(active_value(), 1.5);
}

TEST_F(Slots, restart_restores_the_stored_active_slot_and_falls_back_when_it_is_damaged) {
  flash_good(1.5);
  flash_good(2.5);
  // "Restart": fresh buffers loaded from the store, fresh slots.
  std::vector<std::uint8_t> a2(capacity::kMaxFlashImageBytes), b2(capacity::kMaxFlashImageBytes);
  std::memcpy(a2.data(), store.slot[0].data(), store.slot[0].size());
  std::memcpy(b2.data(), store.slot[1].data(), store.slot[1].size());
  TableSlots restarted;
  ASSERT_EQ(restarted.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::primitives, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(restarted.restore(store.state), FlashStatus::activated);
  EXPECT_EQ(restarted.active_slot(), 1);
  b2[50] ^= 0xFF;  // the active slot's file got damaged: the other slot is used
  TableSlots damaged;
  ASSERT_EQ(damaged.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::primitives, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(damaged.restore(store.state), FlashStatus::activated);
  EXPECT_EQ(damaged.active_slot(), 0);
}

TEST_F(Slots, restart_without_an_active_record_tries_both_slots_newest_first) {
  flash_good(1.5);  // slot A, generation 1
  flash_good(2.5);  // slot B, generation 2
  std::vector<std::uint8_t> a2(capacity::kMaxFlashImageBytes), b2(capacity::kMaxFlashImageBytes);
  std::memcpy(a2.data(), store.slot[0].data(), store.slot[0].size());
  std::memcpy(b2.data(), store.slot[1].data(), store.slot[1].size());
  SlotState no_active = store.state;
  no_active.active = -1;
  TableSlots restarted;
  ASSERT_EQ(restarted.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::primitives, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(restarted.restore(no_active), FlashStatus::activated);
  EXPECT_EQ(restarted.active_slot(), 1);  // the newer table, not only slot A
  b2[50] ^= 0xFF;
  TableSlots damaged;
  ASSERT_EQ(damaged.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::primitives, pk, kModel, &store),
            FlashStatus::idle);
  EXPECT_EQ(damaged.restore(no_active), FlashStatus::activated);
  EXPECT_EQ(damaged.active_slot(), 0);
}

TEST_F(Slots, flash_status_object_reports_status_slot_and_generation) {
  flash_good(1.5);
  CanFrame r;
  ASSERT_TRUE(server.on_request(sdo_upload_request(kNode, x1f57_flash_status, 1), 0, r));
  std::uint32_t v;
  SdoAbort abort;
  ASSERT_TRUE(sdo_decode_response(r, v, abort));
  EXPECT_EQ(v & 0xFF, static_cast<std::uint32_t>(FlashStatus::activated));
  EXPECT_EQ((v >> 16) & 0xFF, 0u);
  EXPECT_EQ(v >> 24, 1u);
}

}  // namespace
}  // namespace walkreach::canopen
