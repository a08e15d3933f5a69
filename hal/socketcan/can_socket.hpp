// One non-blocking SocketCAN raw socket (classic CAN). No heap; counters for what was
// sent, dropped and lost in the kernel (SO_RXQ_OVFL).
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::hal {

struct CanFilter {
  std::uint32_t id;
  std::uint32_t mask;
};

class CanSocket {
 public:
  CanSocket() = default;
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Opens and binds to `ifname`; receives only frames matching one of the filters (all
  // when count is 0). Returns false with errno set on failure.
  // `receive_buffer` sizes the kernel queues, receive and send [bytes]: large for the drive buses (a
  // descheduled process loses nothing), small for an untrusted bus (a flood is dropped by
  // the kernel instead of delaying the frames behind it).
  [[nodiscard]] bool open(const char* ifname, const CanFilter* filters = nullptr, int count = 0,
            int receive_buffer = 4 * 1024 * 1024);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const char* name() const { return name_; }

  // Non-blocking send; false when the kernel queue is full (counted in tx_dropped).
  bool send(const canopen::CanFrame& frame);
  // Non-blocking receive; false when nothing is pending.
  [[nodiscard]] bool receive(canopen::CanFrame& frame);
  // Batched variants (one sendmmsg / recvmmsg system call): the number of frames sent /
  // received. Up to kBatch frames per call.
  static constexpr int kBatch = 64;
  int send_batch(const canopen::CanFrame* frames, int count);
  int receive_batch(canopen::CanFrame* frames, int max);

  std::uint64_t tx_frames() const { return tx_frames_; }
  std::uint64_t tx_dropped() const { return tx_dropped_; }
  std::uint64_t rx_frames() const { return rx_frames_; }
  std::uint32_t rx_overflow() const { return rx_overflow_; }  // frames the kernel dropped for us

 private:
  int fd_ = -1;
  char name_[16] = {};
  std::uint64_t tx_frames_ = 0;
  std::uint64_t tx_dropped_ = 0;
  std::uint64_t rx_frames_ = 0;
  std::uint32_t rx_overflow_ = 0;
};

}  // namespace walkreach::hal
