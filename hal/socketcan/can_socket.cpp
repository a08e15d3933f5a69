#include "hal/socketcan/can_socket.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace walkreach::hal {

CanSocket::~CanSocket() { close(); }

bool CanSocket::open(const char* ifname, const CanFilter* filters, int count, int receive_buffer) {
  close();
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return false;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    const int e = errno;
    ::close(s);
    errno = e;
    return false;
  }
  if (count > 0) {
    can_filter f[16];
    if (count > 16) count = 16;
    for (int i = 0; i < count; ++i) f[i] = can_filter{filters[i].id, filters[i].mask};
    ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, f, static_cast<socklen_t>(sizeof(can_filter) * count));
  }
  const int one = 1;
  ::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  // Room for about a second of traffic: a process descheduled for a while (UML, qemu)
  // must not lose frames. FORCE works as root, the plain call is the fallback.
  const int rcvbuf = receive_buffer;
  if (::setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0)
    ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  // The send side likewise: a raw CAN frame holds its socket's send budget until the
  // receivers have taken it, and an emulated kernel that runs its soft interrupts late
  // (UML under load) otherwise refuses a tick's frames with EAGAIN.
  const int sndbuf = receive_buffer;
  if (::setsockopt(s, SOL_SOCKET, SO_SNDBUFFORCE, &sndbuf, sizeof sndbuf) != 0)
    ::setsockopt(s, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const int e = errno;
    ::close(s);
    errno = e;
    return false;
  }
  fd_ = s;
  std::strncpy(name_, ifname, sizeof name_ - 1);
  return true;
}

void CanSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool CanSocket::send(const canopen::CanFrame& f) {
  if (fd_ < 0) return false;
  can_frame raw{};
  raw.can_id = f.id & CAN_SFF_MASK;
  if (f.extended) raw.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  if (f.remote) raw.can_id |= CAN_RTR_FLAG;
  raw.can_dlc = f.dlc > 8 ? 8 : f.dlc;
  std::memcpy(raw.data, f.data, 8);
  const ssize_t n = ::write(fd_, &raw, sizeof raw);
  if (n != static_cast<ssize_t>(sizeof raw)) {
    ++tx_dropped_;
    return false;
  }
  ++tx_frames_;
  return true;
}

bool CanSocket::receive(canopen::CanFrame& f) {
  if (fd_ < 0) return false;
  can_frame raw{};
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n != static_cast<ssize_t>(sizeof raw)) return false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL)
      std::memcpy(&rx_overflow_, CMSG_DATA(c), sizeof rx_overflow_);
  ++rx_frames_;
  f = canopen::CanFrame{};
  f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  f.remote = (raw.can_id & CAN_RTR_FLAG) != 0;
  const bool error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.id = f.extended ? (raw.can_id & CAN_EFF_MASK) : (raw.can_id & CAN_SFF_MASK);
  if (error) f.remote = true;  // never decoded as data
  f.dlc = raw.can_dlc > 8 ? 8 : raw.can_dlc;
  std::memcpy(f.data, raw.data, 8);
  return true;
}

namespace {

// WALKREACH_CAN_NO_MMSG=1: one system call per frame (diagnosis of emulators).
const bool g_no_mmsg = std::getenv("WALKREACH_CAN_NO_MMSG") != nullptr;

void to_raw(const canopen::CanFrame& f, can_frame& raw) {
  raw = can_frame{};
  raw.can_id = f.id & CAN_SFF_MASK;
  if (f.extended) raw.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  if (f.remote) raw.can_id |= CAN_RTR_FLAG;
  raw.can_dlc = f.dlc > 8 ? 8 : f.dlc;
  std::memcpy(raw.data, f.data, 8);
}

void from_raw(const can_frame& raw, canopen::CanFrame& f) {
  f = canopen::CanFrame{};
  f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  f.remote = (raw.can_id & CAN_RTR_FLAG) != 0 || (raw.can_id & CAN_ERR_FLAG) != 0;  // never decoded as data
  f.id = f.extended ? (raw.can_id & CAN_EFF_MASK) : (raw.can_id & CAN_SFF_MASK);
  f.dlc = raw.can_dlc > 8 ? 8 : raw.can_dlc;
  std::memcpy(f.data, raw.data, 8);
}

}  // namespace

int CanSocket::send_batch(const canopen::CanFrame* frames, int count) {
  if (fd_ < 0 || count <= 0) return 0;
  if (g_no_mmsg) {
    int sent = 0;
    for (int i = 0; i < count; ++i) sent += send(frames[i]) ? 1 : 0;
    return sent;
  }
  if (count > kBatch) count = kBatch;
  can_frame raw[kBatch];
  iovec iov[kBatch];
  mmsghdr msgs[kBatch];
  for (int i = 0; i < count; ++i) {
    to_raw(frames[i], raw[i]);
    iov[i] = iovec{&raw[i], sizeof(can_frame)};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
  }
  int ok = 0;
  // A short write means the kernel had no room at that instant: wait up to 1 ms for room
  // once, then count what still did not go as dropped (the tick must not block).
  for (int attempt = 0; attempt < 2 && ok < count; ++attempt) {
    if (attempt > 0) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1) <= 0) break;
    }
    const int sent = ::sendmmsg(fd_, msgs + ok, static_cast<unsigned>(count - ok), MSG_DONTWAIT);
    if (sent <= 0) continue;
    ok += sent;
  }
  tx_frames_ += static_cast<std::uint64_t>(ok);
  tx_dropped_ += static_cast<std::uint64_t>(count - ok);
  return ok;
}

int CanSocket::receive_batch(canopen::CanFrame* frames, int max) {
  if (fd_ < 0 || max <= 0) return 0;
  if (g_no_mmsg) {
    int n = 0;
    while (n < max && receive(frames[n])) ++n;
    return n;
  }
  if (max > kBatch) max = kBatch;
  can_frame raw[kBatch];
  iovec iov[kBatch];
  mmsghdr msgs[kBatch];
  constexpr std::size_t kControl = CMSG_SPACE(sizeof(std::uint32_t)) + 32;
  alignas(cmsghdr) char control[kBatch][kControl];
  for (int i = 0; i < max; ++i) {
    iov[i] = iovec{&raw[i], sizeof(can_frame)};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = kControl;
  }
  const int n = ::recvmmsg(fd_, msgs, static_cast<unsigned>(max), MSG_DONTWAIT, nullptr);
  if (n <= 0) return 0;
  for (int i = 0; i < n; ++i) {
    from_raw(raw[i], frames[i]);
    msghdr* m = &msgs[i].msg_hdr;
    for (cmsghdr* c = CMSG_FIRSTHDR(m); c != nullptr; c = CMSG_NXTHDR(m, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL)
        std::memcpy(&rx_overflow_, CMSG_DATA(c), sizeof rx_overflow_);
  }
  rx_frames_ += static_cast<std::uint64_t>(n);
  return n;
}

}  // namespace walkreach::hal
