// A/B table slots on the Linux target's file system (canopen::SlotStore): slot-a.bin,
// slot-b.bin and ab-state in one directory. Every file is written as CANopenLinux stores
// parameters: to NAME.tmp, fsync, rename over NAME, fsync of the directory — a power cut
// leaves the old file or the new one, never a mix. The slot file is written before the
// state that names it. Commits run on a worker thread so a slow disk never holds the 5 ms
// tick; the tick polls the result.
#pragma once

#include <pthread.h>
#include <semaphore.h>

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "firmware/canopen/table_slots.hpp"

namespace walkreach::app {

class SlotFiles final : public canopen::SlotStore {
 public:
  // Starts the worker; `dir` must exist. false with a message on failure.
  bool open(const char* dir);
  // Reads ab-state and the slot files into `buffers`. A missing or damaged state file
  // gives an empty state (no active table).
  canopen::SlotState load(const canopen::SlotBuffers& buffers);

  bool begin_commit(int slot, const std::uint8_t* image, std::size_t size, const canopen::SlotState& state) override;
  Result poll_commit() override;
  const char* error() const { return error_; }

 private:
  static void* worker_main(void* self);
  bool commit();
  bool write_atomic(const char* name, const std::uint8_t* data, std::size_t size);

  char dir_[200] = {};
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
