// A/B table slots on the Linux target's file system (canopen::SlotStore): slot-a.bin,
// slot-b.bin and ab-state in one directory, each name after a prefix of the slot pair (the
// primitive table's none, the model table's "model-"). Every file is written as CANopenLinux stores
// parameters: to NAME.tmp, fsync, rename over NAME, fsync of the directory — a power cut
// leaves the old file or the new one, never a mix. The slot file is written before the
// state that names it. Commits run on a worker thread so a slow disk never holds the 5 ms
// tick; the tick polls the result.
//
// Also the controller's public key (--public-key), which every slot image is verified
// against: loaded and checked here, at start-up (docs/can.md "Signature").
#pragma once

#include <pthread.h>
#include <semaphore.h>

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "firmware/canopen/table_slots.hpp"

namespace walkreach::app {

// Why a --public-key argument is refused. Names are stable.
enum class [[nodiscard]] PublicKeyStatus : std::uint8_t {
  ok = 0,
  unreadable = 1,         // not 64 hex digits and not a readable file
  not_64_hex_digits = 2,  // the text is not exactly 64 hex digits (whitespace around allowed)
  non_canonical = 3,      // canopen::PointStatus::non_canonical (y >= p, or x = 0 with the sign bit)
  not_on_curve = 4,       // canopen::PointStatus::not_on_curve
  small_order = 5,        // canopen::PointStatus::small_order: forgeable without a secret key
};
const char* name(PublicKeyStatus s);
const char* describe(PublicKeyStatus s);  // one human sentence

// The Ed25519 public key from `arg`: 64 hex digits, or a file holding them (as written by
// `walkreach keygen`, PREFIX.pub). ok only for a key canopen::check_public_key accepts.
PublicKeyStatus load_public_key(const char* arg, std::uint8_t key[32]);
// The same, printing why a key is refused on stderr ("walkreach-controller: --public-key
// ...: refused: NAME: SENTENCE"). true when the key is usable.
[[nodiscard]] bool load_public_key_or_report(const char* arg, std::uint8_t key[32]);

class SlotFiles final : public canopen::SlotStore {
 public:
  // Starts the worker; `dir` must exist; `prefix` comes before every file name. false with
  // a message on failure.
  [[nodiscard]] bool open(const char* dir, const char* prefix = "");
  // Reads ab-state and the slot files into `buffers`. A missing or damaged state file
  // gives an empty state (no active table).
  canopen::SlotState load(const canopen::SlotBuffers& buffers);

  [[nodiscard]] bool begin_commit(int slot, const std::uint8_t* image, std::size_t size, const canopen::SlotState& state) override;
  Result poll_commit() override;
  const char* error() const { return error_; }

 private:
  static void* worker_main(void* self);
  [[nodiscard]] bool commit();
  [[nodiscard]] bool write_atomic(const char* name, const std::uint8_t* data, std::size_t size);

  void path_of(const char* base, char* out, std::size_t size) const;  // DIR/PREFIXbase

  char dir_[200] = {};
  char prefix_[32] = {};
  const char* error_ = "";
  pthread_t worker_{};
  sem_t job_{};
  std::atomic<int> result_{0};  // SlotStore::Result
  int slot_ = 0;
  const std::uint8_t* image_ = nullptr;
  std::size_t size_ = 0;
  canopen::SlotState state_{};
};

}  // namespace walkreach::app
