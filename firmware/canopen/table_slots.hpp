// A/B table slots, flashed over SDO in the style of CiA 302-3 program download:
//   0x1F50:1 program data (domain, write): the signed image, into the INACTIVE slot;
//   0x1F51:1 program control (u8): 1 = verify and activate, 3 = clear the inactive slot;
//   0x1F56:1 program software identification (u32, read): CRC-32 of the active table;
//   0x1F57:1 flash status (u32, read): FlashStatus | TableStatus << 8 | slot << 16 | generation << 24.
// The image is a walkreach table (firmware/tables/table.hpp) followed by a 64-byte Ed25519
// signature of the table bytes. Before the swap it must parse (magic, version, capacities,
// CRC-32, content hash, finite numbers), be of the kind the slot pair holds (a model table
// never becomes the primitive table), be made for this robot model (model hash) and carry
// a valid signature by the key the controller stores (a key of small order or a
// non-canonical one is refused at init: nothing then ever activates). Only then is it persisted
// (SlotStore: write, fsync, rename) and made active; any failure, an interrupted or
// aborted download leaves the active table as it was and reports why.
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
};
const char* name(FlashStatus s);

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
  FlashStatus init(const SlotBuffers& buffers, tables::TableKind kind, const std::uint8_t public_key[32],
                   std::uint64_t model_hash, SlotStore* store);
  // Start-up: the stored state with the slot images already loaded into the buffers. Each
  // slot is verified again (blocking); the active one must pass, else the other is tried.
  FlashStatus restore(const SlotState& state);

  // Bounded verification / persistence work; call once per tick.
  void process();

  FlashStatus status() const { return status_; }
  tables::TableStatus detail() const { return detail_; }
  tables::TableKind kind() const { return kind_; }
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
