// Two CiA 302-3 programs behind one SDO server (ProgramDictionary): the primitive table
// (program 1) and the model table (program 2) land each in its own A/B slot pair, with its
// own status objects; a table sent to the other program's pair is refused there and
// nothing changes in the other; sub-indices and objects no pair holds are refused with the
// CiA 301 abort codes; an interrupted download aborts in its own pair only. The model pair
// takes any model unless one is pinned; a new model hash refuses primitives of the old
// model; the owner's content check refuses a table before the swap and at restore.
// Truth: the slots' own status and active tables, the store's commits, the SDO aborts.
#include <gtest/gtest.h>
#include <sodium.h>

#include <vector>

#include "firmware/canopen/program_dictionary.hpp"
#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "tests/can/slot_fixture.hpp"

namespace walkreach::canopen {
namespace {

using test::make_table;
using test::MemoryStore;
using test::sign;

constexpr std::uint64_t kModel = 0x1122334455667788ull;
constexpr std::uint8_t kNode = 0x10;
constexpr std::uint8_t kPrimitives = 1, kModelProgram = 2;

double first_value(const TableSlots& pair) {
  tables::TableSection s;
  if (pair.active_table() == nullptr ||
      pair.active_table()->find(1, tables::ElementType::f64, 4, s) != tables::TableStatus::ok)
    return -1.0;
  return s.f64(0);
}

// A content check that refuses tables whose first value is `refuse`, and counts its calls.
struct RefuseValue {
  double refuse = 0.0;
  int calls = 0;
};
bool refuse_value(const std::uint8_t*, const tables::TableView& table, void* context) {
  auto* c = static_cast<RefuseValue*>(context);
  ++c->calls;
  tables::TableSection s;
  return table.find(1, tables::ElementType::f64, 4, s) == tables::TableStatus::ok && s.f64(0) != c->refuse;
}

struct Programs : ::testing::Test {
  std::vector<std::uint8_t> buffer[4];
  std::uint8_t pk[32], sk[64];
  MemoryStore store, model_store;
  TableSlots slots, model_slots;
  ProgramDictionary programs;
  SdoServer server;

  SlotBuffers buffers(int pair) {
    return SlotBuffers{{buffer[2 * pair].data(), buffer[2 * pair + 1].data()}, capacity::kMaxFlashImageBytes};
  }
  void SetUp() override {
    ASSERT_GE(sodium_init(), 0);
    crypto_sign_keypair(pk, sk);  // throwaway test key pair
    for (auto& b : buffer) b.assign(capacity::kMaxFlashImageBytes, 0);
    ASSERT_EQ(slots.init(buffers(0), tables::TableKind::primitives, pk, kModel, &store), FlashStatus::idle);
    ASSERT_EQ(model_slots.init(buffers(1), tables::TableKind::model, pk, 0, &model_store), FlashStatus::idle);
    ASSERT_TRUE(programs.add(&slots));
    ASSERT_TRUE(programs.add(&model_slots));
    server.init(kNode, &programs);
  }
  // Downloads and activates `table` (signed here) into `program`; the pair's final status.
  FlashStatus flash(std::uint8_t program, const std::vector<std::uint8_t>& table) {
    TableSlots* pair = program == kPrimitives ? &slots : &model_slots;
    EXPECT_EQ(test::sdo_download(server, kNode, program, sign(table, sk)), SdoBlockDownload::State::done);
    EXPECT_EQ(pair->status(), FlashStatus::received);
    EXPECT_EQ(test::sdo_program_control(server, kNode, program, 1), SdoAbort::none);
    test::finish_verification(*pair);
    return pair->status();
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) {
    std::uint32_t v = 0;
    EXPECT_EQ(test::sdo_read_u32(server, kNode, index, sub, v), SdoAbort::none) << std::hex << index << ":" << int(sub);
    return v;
  }
};

TEST_F(Programs, each_program_lands_in_its_own_slot_pair_with_its_own_status_objects) {
  EXPECT_EQ(program_of(tables::TableKind::primitives), kPrimitives);
  EXPECT_EQ(program_of(tables::TableKind::model), kModelProgram);
  ASSERT_EQ(flash(kModelProgram, make_table(kModel, 1.25, tables::TableKind::model)), FlashStatus::activated);
  EXPECT_EQ(model_slots.active_slot(), 0);
  EXPECT_EQ(slots.active_table(), nullptr);
  EXPECT_EQ(model_store.commits, 1);
  EXPECT_EQ(store.commits, 0);
  ASSERT_EQ(flash(kPrimitives, make_table(kModel, 7.5)), FlashStatus::activated);
  ASSERT_EQ(flash(kModelProgram, make_table(kModel, 2.25, tables::TableKind::model)), FlashStatus::activated);
  EXPECT_EQ(model_slots.active_slot(), 1);  // A/B alternate within the model pair
  EXPECT_EQ(model_slots.active_generation(), 2u);
  EXPECT_EQ(slots.active_slot(), 0);        // the primitive pair is untouched
  EXPECT_EQ(slots.active_generation(), 1u);
  EXPECT_DOUBLE_EQ(first_value(model_slots), 2.25);
  EXPECT_DOUBLE_EQ(first_value(slots), 7.5);
  // 0x1F56:p and 0x1F57:p per program
  EXPECT_EQ(read(x1f56_program_identification, kPrimitives), slots.active_crc());
  EXPECT_EQ(read(x1f56_program_identification, kModelProgram), model_slots.active_crc());
  EXPECT_NE(slots.active_crc(), model_slots.active_crc());
  const std::uint32_t primitive_status = read(x1f57_flash_status, kPrimitives);
  const std::uint32_t model_status = read(x1f57_flash_status, kModelProgram);
  EXPECT_EQ((primitive_status >> 16) & 0xFF, 0u);  // slot A, generation 1
  EXPECT_EQ(primitive_status >> 24, 1u);
  EXPECT_EQ((model_status >> 16) & 0xFF, 1u);      // slot B, generation 2
  EXPECT_EQ(model_status >> 24, 2u);
  EXPECT_FALSE(programs.busy());
}

TEST_F(Programs, a_table_sent_to_the_other_program_is_refused_there_and_nothing_else_changes) {
  ASSERT_EQ(flash(kPrimitives, make_table(kModel, 7.5)), FlashStatus::activated);
  EXPECT_EQ(flash(kModelProgram, make_table(kModel, 1.0, tables::TableKind::primitives)), FlashStatus::kind_mismatch);
  EXPECT_EQ(model_slots.detail(), tables::TableStatus::wrong_kind);
  EXPECT_EQ(model_slots.active_table(), nullptr);
  EXPECT_EQ(flash(kPrimitives, make_table(kModel, 1.0, tables::TableKind::model)), FlashStatus::kind_mismatch);
  EXPECT_DOUBLE_EQ(first_value(slots), 7.5);
  EXPECT_EQ(store.commits, 1);
  EXPECT_EQ(model_store.commits, 0);
}

TEST_F(Programs, sub_indices_and_objects_no_pair_holds_are_refused) {
  std::uint32_t v = 0;
  EXPECT_EQ(test::sdo_read_u32(server, kNode, x1f57_flash_status, 3, v), SdoAbort::no_subindex);
  EXPECT_EQ(test::sdo_read_u32(server, kNode, x1f57_flash_status, 0, v), SdoAbort::no_subindex);
  EXPECT_EQ(test::sdo_read_u32(server, kNode, 0x1234, 1, v), SdoAbort::no_object);
  EXPECT_EQ(test::sdo_read_u32(server, kNode, 0x1000, 0, v), SdoAbort::none);  // device type
  EXPECT_EQ(test::sdo_program_control(server, kNode, 3, 1), SdoAbort::no_subindex);
  // a download into 0x1F50:3 is refused at its start: no domain there (CiA 301: unsupported access)
  CanFrame first, r;
  SdoBlockDownload client;
  const auto image = sign(make_table(kModel, 1.0), sk);
  client.start(kNode, x1f50_program_data, 3, image.data(), static_cast<std::uint32_t>(image.size()), first);
  ASSERT_TRUE(server.on_request(first, 0, r));
  CanFrame out[128];
  static_cast<void>(client.on_response(r, out, 128));
  EXPECT_EQ(client.state(), SdoBlockDownload::State::aborted);
  EXPECT_EQ(client.abort_code(), SdoAbort::unsupported_access);
  EXPECT_EQ(slots.status(), FlashStatus::idle);
  EXPECT_EQ(model_slots.status(), FlashStatus::idle);
  // the router takes one pair per program, at most two, and no pair without a program
  EXPECT_FALSE(programs.add(&slots));
  TableSlots any;
  static_cast<void>(any.init(buffers(0), tables::TableKind::any, pk, kModel, &store));
  ProgramDictionary fresh;
  EXPECT_FALSE(fresh.add(&any));
  EXPECT_FALSE(fresh.add(nullptr));
}

TEST_F(Programs, an_interrupted_model_download_aborts_in_the_model_pair_only) {
  ASSERT_EQ(flash(kPrimitives, make_table(kModel, 7.5)), FlashStatus::activated);
  const auto big = sign(make_table(kModel, 3.0, tables::TableKind::model, 2000), sk);
  EXPECT_NE(test::sdo_download(server, kNode, kModelProgram, big, 20), SdoBlockDownload::State::done);
  EXPECT_EQ(model_slots.status(), FlashStatus::receiving);
  EXPECT_TRUE(programs.busy());
  CanFrame timeout;
  ASSERT_TRUE(server.process(5000000, timeout));  // SDO timeout
  EXPECT_EQ(model_slots.status(), FlashStatus::transfer_aborted);
  EXPECT_EQ(slots.status(), FlashStatus::activated);
  EXPECT_DOUBLE_EQ(first_value(slots), 7.5);
  EXPECT_FALSE(programs.busy());
  // the next download into either program works
  EXPECT_EQ(flash(kModelProgram, make_table(kModel, 3.0, tables::TableKind::model)), FlashStatus::activated);
}

TEST_F(Programs, an_unpinned_model_pair_takes_any_model_a_pinned_one_refuses_another) {
  EXPECT_EQ(flash(kModelProgram, make_table(kModel + 5, 1.0, tables::TableKind::model)), FlashStatus::activated);
  TableSlots pinned;
  ASSERT_EQ(pinned.init(buffers(1), tables::TableKind::model, pk, kModel, &model_store), FlashStatus::idle);
  server.init(kNode, &pinned);
  ASSERT_EQ(test::sdo_download(server, kNode, kModelProgram, sign(make_table(kModel + 5, 2.0, tables::TableKind::model), sk)),
            SdoBlockDownload::State::done);
  EXPECT_EQ(test::sdo_program_control(server, kNode, kModelProgram, 1), SdoAbort::none);
  EXPECT_EQ(pinned.status(), FlashStatus::model_mismatch);
  EXPECT_EQ(pinned.active_table(), nullptr);
}

TEST_F(Programs, a_new_model_hash_refuses_primitives_of_the_old_model) {
  ASSERT_EQ(flash(kPrimitives, make_table(kModel, 7.5)), FlashStatus::activated);
  slots.set_model_hash(kModel + 1);  // a model table for another robot became active
  EXPECT_EQ(flash(kPrimitives, make_table(kModel, 8.5)), FlashStatus::model_mismatch);
  EXPECT_DOUBLE_EQ(first_value(slots), 7.5);
  EXPECT_EQ(flash(kPrimitives, make_table(kModel + 1, 9.5)), FlashStatus::activated);
  EXPECT_DOUBLE_EQ(first_value(slots), 9.5);
}

TEST_F(Programs, the_content_check_refuses_before_the_swap_and_at_restore) {
  RefuseValue check{9.0};
  model_slots.set_content_check(&refuse_value, &check);
  ASSERT_EQ(flash(kModelProgram, make_table(kModel, 1.0, tables::TableKind::model)), FlashStatus::activated);
  EXPECT_EQ(check.calls, 1);
  EXPECT_EQ(flash(kModelProgram, make_table(kModel, 9.0, tables::TableKind::model)), FlashStatus::content_refused);
  EXPECT_EQ(check.calls, 2);
  EXPECT_EQ(model_store.commits, 1);  // nothing stored
  EXPECT_EQ(model_slots.active_slot(), 0);
  EXPECT_DOUBLE_EQ(first_value(model_slots), 1.0);
  ASSERT_EQ(flash(kModelProgram, make_table(kModel, 2.0, tables::TableKind::model)), FlashStatus::activated);
  EXPECT_EQ(model_slots.active_slot(), 1);
  // Restart with a check that refuses the active slot's table: the other slot is active.
  std::vector<std::uint8_t> a2(capacity::kMaxFlashImageBytes), b2(capacity::kMaxFlashImageBytes);
  std::copy(model_store.slot[0].begin(), model_store.slot[0].end(), a2.begin());
  std::copy(model_store.slot[1].begin(), model_store.slot[1].end(), b2.begin());
  TableSlots restarted;
  ASSERT_EQ(restarted.init(SlotBuffers{{a2.data(), b2.data()}, a2.size()}, tables::TableKind::model, pk, 0, &model_store),
            FlashStatus::idle);
  RefuseValue refuse_newest{2.0};
  restarted.set_content_check(&refuse_value, &refuse_newest);
  EXPECT_EQ(restarted.restore(model_store.state), FlashStatus::activated);
  EXPECT_EQ(restarted.active_slot(), 0);
  EXPECT_DOUBLE_EQ(first_value(restarted), 1.0);
  EXPECT_GE(refuse_newest.calls, 2);
}

}  // namespace
}  // namespace walkreach::canopen
