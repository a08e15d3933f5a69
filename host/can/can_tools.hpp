// Shared pieces of the CAN host tools (goal, flash, monitor, keygen): a blocking-with-
// timeout wrapper around the SocketCAN socket and Ed25519 keys in hex files (libsodium).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/canopen/can_frame.hpp"
#include "hal/socketcan/can_socket.hpp"

namespace walkreach::host {

struct CanToolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class HostBus {
 public:
  explicit HostBus(const std::string& ifname);  // throws CanToolError
  void send(const canopen::CanFrame& frame);     // retries briefly when the queue is full
  int send_many(const canopen::CanFrame* frames, int count);
  // Next frame within timeout_s; false on timeout.
  [[nodiscard]] bool receive(canopen::CanFrame& frame, double timeout_s);
  // A frame already queued, or one arriving before `deadline` (now_s() clock). Queued frames
  // are read even after the deadline: a tool descheduled past its deadline (a loaded host,
  // UML's one CPU shared with real-time processes) still sees the answers that came in time.
  [[nodiscard]] bool receive_until(canopen::CanFrame& frame, double deadline);
  int fd() const { return socket_.fd(); }

 private:
  hal::CanSocket socket_;
  std::string name_;
};

double now_s();
std::vector<std::uint8_t> read_hex_file(const std::string& path, std::size_t bytes);  // throws
std::string to_hex(const std::uint8_t* data, std::size_t n);

}  // namespace walkreach::host
