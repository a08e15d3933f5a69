// vcan smoke test program: sends frame 0x321 [8] 01..08 on the given interface, then waits
// up to 3 s for frame 0x322 and prints it. Exit 0 only if the frame came back with the
// expected payload (sent by cansend from tests/vcan/smoke.sh). Plain SocketCAN, no heap.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  const char* ifname = argc > 1 ? argv[1] : "vcan0";
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    std::perror("socket(PF_CAN)");
    return 1;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    std::perror("SIOCGIFINDEX");
    return 1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    std::perror("bind");
    return 1;
  }
  can_filter filter{0x322, CAN_SFF_MASK};
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter);

  can_frame tx{};
  tx.can_id = 0x321;
  tx.can_dlc = 8;
  for (int i = 0; i < 8; ++i) tx.data[i] = static_cast<unsigned char>(i + 1);
  if (write(s, &tx, sizeof tx) != static_cast<ssize_t>(sizeof tx)) {
    std::perror("write");
    return 1;
  }
  std::printf("sent 321#0102030405060708 on %s\n", ifname);
  std::fflush(stdout);

  // The reply is sent when candump has seen 0x321 (smoke.sh): 10 s covers a loaded host
  // under UML and qemu.
  pollfd p{s, POLLIN, 0};
  if (poll(&p, 1, 10000) != 1) {
    std::fprintf(stderr, "no frame 0x322 within 10 s\n");
    return 1;
  }
  can_frame rx{};
  if (read(s, &rx, sizeof rx) != static_cast<ssize_t>(sizeof rx)) {
    std::perror("read");
    return 1;
  }
  std::printf("received %03X#", rx.can_id & CAN_SFF_MASK);
  for (int i = 0; i < rx.can_dlc; ++i) std::printf("%02X", rx.data[i]);
  std::printf("\n");
  close(s);
  const unsigned char expected[4] = {0xCA, 0xFE, 0xF0, 0x0D};
  return (rx.can_dlc == 4 && std::memcmp(rx.data, expected, 4) == 0) ? 0 : 1;
}
