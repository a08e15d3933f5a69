#include "hal/linux/monotonic_clock.hpp"
#include "host/can/can_tools.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace walkreach::host {

double now_s() { return linux_support::monotonic_s(); }

HostBus::HostBus(const std::string& ifname) : name_(ifname) {
  if (!socket_.open(ifname.c_str()))
    throw CanToolError("cannot open CAN interface '" + ifname + "': " + std::strerror(errno));
}

void HostBus::send(const canopen::CanFrame& frame) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (socket_.send(frame)) return;
    timespec pause{0, 1000000};
    nanosleep(&pause, nullptr);
  }
  throw CanToolError("cannot send on '" + name_ + "': transmit queue stays full");
}

int HostBus::send_many(const canopen::CanFrame* frames, int count) {
  int done = 0;
  for (int attempt = 0; done < count && attempt < 2000; ++attempt) {
    done += socket_.send_batch(frames + done, count - done);
    if (done < count) {
      timespec pause{0, 500000};
      nanosleep(&pause, nullptr);
    }
  }
  if (done < count) throw CanToolError("cannot send on '" + name_ + "': transmit queue stays full");
  return done;
}

bool HostBus::receive(canopen::CanFrame& frame, double timeout_s) {
  const double until = now_s() + timeout_s;
  for (;;) {
    if (socket_.receive(frame)) return true;
    const double left = until - now_s();
    if (left <= 0) return false;
    pollfd p{socket_.fd(), POLLIN, 0};
    poll(&p, 1, static_cast<int>(left * 1000) + 1);
  }
}

bool HostBus::receive_until(canopen::CanFrame& frame, double deadline) {
  const double left = deadline - now_s();
  return receive(frame, left > 0.0 ? left : 0.0);
}

std::vector<std::uint8_t> read_hex_file(const std::string& path, std::size_t bytes) {
  std::ifstream in(path);
  if (!in) throw CanToolError("cannot read key file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::uint8_t> out;
  int half = -1;
  for (char c : text) {
    int v = -1;
    if (c >= '0' && c <= '9') v = c - '0';
    else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
    else continue;
    if (half < 0) half = v;
    else out.push_back(static_cast<std::uint8_t>(half << 4 | v)), half = -1;
    if (out.size() == bytes) return out;
  }
  throw CanToolError("key file '" + path + "' holds fewer than " + std::to_string(bytes) + " hex bytes");
}

std::string to_hex(const std::uint8_t* data, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += digits[data[i] >> 4], s += digits[data[i] & 15];
  return s;
}

}  // namespace walkreach::host
