// A/B table slots, flashed over SDO in the style of CiA 302-3 program download. Each slot
// pair holds one kind of table, as one CiA 302-3 program: program 1 the primitive table,
// program 2 the model table (program_of); the sub-index of every object is the program:
//   0x1F50:p program data (domain, write): the signed image, into the INACTIVE slot;
//   0x1F51:p program control (u8): 1 = verify and activate, 3 = clear the inactive slot;
//   0x1F56:p program software identification (u32, read): CRC-32 of the active table;
//   0x1F57:p flash status (u32, read): FlashStatus | TableStatus << 8 | slot << 16 | generation << 24.
// ProgramDictionary (program_dictionary.hpp) routes one SDO server to several pairs.
// The image is a walkreach table (firmware/tables/table.hpp) followed by a 64-byte Ed25519
// signature of the table bytes. Before the swap it must parse (magic, version, capacities,
// CRC-32, content hash, finite numbers), be of the kind the slot pair holds (a model table
// never becomes the primitive table), be made for this robot model (model hash; a model
// table's own hash is checked only when the controller pins one), carry a valid signature
// by the key the controller stores (a key of small order or a non-canonical one is refused
// at init: nothing then ever activates), and pass the owner's content check, if it set one
// (the model loads, the primitives fit the model). Only then is it persisted (SlotStore:
// write, fsync, rename) and made active; any failure, an interrupted or aborted download
// leaves the active table as it was and reports why.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/canopen/ed25519.hpp"
#include "firmware/canopen/sdo_server.hpp"
#include "firmware/common/capacity.hpp"
#include "firmware/tables/table.hpp"

namespace walkreach::canopen {

inline constexpr std::uint16_t x1f50_program_data = 0x1F50;
inline constexpr std::uint16_t x1f51_program_control = 0x1F51;
inline constexpr std::uint16_t x1f56_program_identification = 0x1F56;
inline constexpr std::uint16_t x1f57_flash_status = 0x1F57;
// One of the four objects above (their sub-index is the program).
constexpr bool is_program_object(std::uint16_t index) {
  return index == x1f50_program_data || index == x1f51_program_control || index == x1f56_program_identification ||
         index == x1f57_flash_status;
}

enum class [[nodiscard]] FlashStatus : std::uint8_t {
  idle = 0,
  receiving = 1,
  received = 2,           // complete, waiting for 0x1F51 = 1
  verifying = 3,
  persisting = 4,
  activated = 5,          // the new table is active (and stored)
  transfer_aborted = 6,   // SDO abort or timeout: the download was interrupted
  size_mismatch = 7,      // image size is not table size + signature (an unsigned image; detail: truncated)
  table_invalid = 8,      // parse failed: detail holds the TableStatus
  model_mismatch = 9,     // made for another robot model
  signature_invalid = 10,
  persist_failed = 11,
  busy = 12,              // a download while verifying or persisting
  nothing_to_activate = 13,
  kind_mismatch = 14,     // the table's kind is not the slot pair's (detail: wrong_kind)
  key_refused = 15,       // the stored public key is unusable (key_status() says why): nothing activates
  content_refused = 16,   // the owner's content check refused the table (the owner says why)
};
const char* name(FlashStatus s);

// The CiA 302-3 program number (the sub-index of 0x1F50..0x1F57) of a slot pair holding
// `kind`: 1 the primitive table, 2 the model table, 0 none (no other kind is flashed).
constexpr std::uint8_t program_of(tables::TableKind kind) {
  return kind == tables::TableKind::primitives ? 1 : kind == tables::TableKind::model ? 2 : 0;
}

// A check of a table's content beyond the container, by the pair's owner (e.g. the model
// loads into the firmware's Model): `image` the table's bytes, `table` its parsed view;
// true to accept. Runs once, before the swap and at restore; it may block for one tick.
using ContentCheck = bool (*)(const std::uint8_t* image, const tables::TableView& table, void* context);

// Persistent A/B state: which slot is active, and what each slot holds.
struct SlotState {
  std::int8_t active = -1;            // 0 = A, 1 = B, -1 none
  std::uint32_t generation[2] = {};   // increases with every activation
  std::uint32_t size[2] = {};         // image bytes (table + signature); 0 = empty
};

// Durable storage of slots and state, implemented by the app (files) or tests (memory).
// commit() may complete later (a worker thread): poll_commit() reports it.
class SlotStore {
 public:
  enum class [[nodiscard]] Result : std::uint8_t { pending = 0, done = 1, failed = 2 };
  [[nodiscard]] virtual bool begin_commit(int slot, const std::uint8_t* image, std::size_t size, const SlotState& state) = 0;
  virtual Result poll_commit() = 0;

 protected:
  ~SlotStore() = default;
};

struct SlotBuffers {
  std::uint8_t* image[2] = {nullptr, nullptr};
  std::size_t capacity = 0;  // bytes of each buffer (>= capacity::kMaxFlashImageBytes)
};

class TableSlots final : public SdoObjectDictionary {
 public:
  // `kind`: what this slot pair holds (TableKind::any is no kind: every table is then
  // refused as kind_mismatch). `public_key`: the Ed25519 key flashed images must be signed
  // with; checked here (check_public_key): a refused key gives key_refused, and then no
  // table is ever activated. Returns idle or key_refused.
  // `model_hash`: the robot model every table must be made for; for a model pair, 0 takes
  // any model table (its hash is then the robot's), non-zero pins it.
  FlashStatus init(const SlotBuffers& buffers, tables::TableKind kind, const std::uint8_t public_key[32],
                   std::uint64_t model_hash, SlotStore* store);
  // A new robot model (a model table activated): tables flashed from now on must be made
  // for it. The active table is not re-checked here: its owner does (load_primitive_table).
  void set_model_hash(std::uint64_t model_hash) { model_hash_ = model_hash; }
  void set_content_check(ContentCheck check, void* context) { check_ = check, check_context_ = context; }
  // Start-up: the stored state with the slot images already loaded into the buffers. Each
  // slot is verified again (blocking); the active one must pass, else the other is tried.
  FlashStatus restore(const SlotState& state);

  // Bounded verification / persistence work; call once per tick.
  void process();

  FlashStatus status() const { return status_; }
  tables::TableStatus detail() const { return detail_; }
  tables::TableKind kind() const { return kind_; }
  std::uint8_t program() const { return program_of(kind_); }
  PointStatus key_status() const { return key_status_; }
  VerifyStatus verify_status() const { return verifier_.status(); }  // of the last verification
  int active_slot() const { return state_.active; }
  const SlotState& state() const { return state_; }
  const tables::TableView* active_table() const { return state_.active >= 0 ? &view_ : nullptr; }
  std::uint32_t active_crc() const;
  std::uint32_t active_generation() const { return state_.active >= 0 ? state_.generation[state_.active] : 0; }
  bool busy() const {
    return status_ == FlashStatus::receiving || status_ == FlashStatus::verifying || status_ == FlashStatus::persisting;
  }
  std::uint32_t events() const { return events_; }  // changes whenever status changes

  // SdoObjectDictionary
  SdoAbort read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) override;
  SdoAbort write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) override;
  bool is_domain(std::uint16_t index, std::uint8_t sub) override;
  SdoAbort domain_begin(std::uint16_t index, std::uint8_t sub, std::uint32_t size) override;
  SdoAbort domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) override;
  SdoAbort domain_end(std::uint32_t total) override;
  void domain_abort(SdoAbort reason) override;

 private:
  int inactive() const { return state_.active == 0 ? 1 : 0; }
  void set(FlashStatus s, tables::TableStatus detail = tables::TableStatus::ok);
  // Checks everything but the signature; on success `table_size` is the table's bytes.
  FlashStatus check_image(const std::uint8_t* image, std::size_t size, tables::TableStatus& detail,
                          std::size_t& table_size);

  SlotBuffers buffers_{};
  tables::TableKind kind_ = tables::TableKind::any;
  std::uint8_t public_key_[32] = {};
  PointStatus key_status_ = PointStatus::small_order;  // until init() checked a key
  std::uint64_t model_hash_ = 0;
  ContentCheck check_ = nullptr;
  void* check_context_ = nullptr;
  SlotStore* store_ = nullptr;
  SlotState state_{};
  FlashStatus status_ = FlashStatus::idle;
  tables::TableStatus detail_ = tables::TableStatus::ok;
  std::uint32_t received_ = 0;  // bytes in the inactive slot
  std::size_t table_size_ = 0;
  tables::TableView view_;      // of the active slot
  tables::TableView candidate_; // of the slot being verified
  Ed25519Verifier verifier_;
  std::uint32_t events_ = 0;
};

}  // namespace walkreach::canopen
