// Test tool: floods a CAN interface at a fixed rate, in bursts of one sendmmsg every 5 ms
// (cangen's one-frame-per-nanosleep cannot reach 10,000 frames/s under User-Mode Linux).
//   can_flood IF ID RATE SECONDS [goal|random]
// goal: valid goal frames (2.0 m, 0, 0.2 m) with an incrementing sequence; random: random
// ids (0x000-0x7FF), DLC 0-8 and data. Prints the frames sent, the achieved rate, the goal
// sequences used and the CLOCK_REALTIME time of the first and the last frame sent (the clock
// candump stamps frames with: a check can tell what came while the flood ran).
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/canopen/can_frame.hpp"
#include "hal/socketcan/can_socket.hpp"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: can_flood IF ID RATE SECONDS [goal|random]\n");
    return 2;
  }
  const char* ifname = argv[1];
  const auto id = static_cast<std::uint32_t>(std::strtoul(argv[2], nullptr, 16));
  const double rate = std::atof(argv[3]);
  const double seconds = std::atof(argv[4]);
  const bool random = argc > 5 && std::strcmp(argv[5], "random") == 0;
  walkreach::hal::CanSocket s;
  if (!s.open(ifname)) {
    std::perror("can_flood: open");
    return 1;
  }
  std::srand(12345);
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  const double t0 = static_cast<double>(start.tv_sec) + start.tv_nsec * 1e-9;
  double t = t0;
  std::uint64_t sent = 0;
  constexpr std::uint16_t kFirstSequence = 1000;
  std::uint16_t sequence = kFirstSequence;
  double first_at = 0.0, last_at = 0.0;  // CLOCK_REALTIME of the first / last frame sent
  timespec next = start;
  while (t - t0 < seconds) {
    next.tv_nsec += 5000000;
    if (next.tv_nsec >= 1000000000) next.tv_nsec -= 1000000000, ++next.tv_sec;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    t = static_cast<double>(now.tv_sec) + now.tv_nsec * 1e-9;
    // Frames owed so far at `rate`, sent in one batch.
    auto owed = static_cast<std::int64_t>((t - t0) * rate) - static_cast<std::int64_t>(sent);
    while (owed > 0) {
      walkreach::canopen::CanFrame batch[walkreach::hal::CanSocket::kBatch];
      const int n = owed > walkreach::hal::CanSocket::kBatch ? walkreach::hal::CanSocket::kBatch : static_cast<int>(owed);
      for (int i = 0; i < n; ++i) {
        walkreach::canopen::CanFrame& f = batch[i];
        f = walkreach::canopen::CanFrame{};
        if (random) {
          f.id = static_cast<std::uint32_t>(std::rand() & 0x7FF);
          f.dlc = static_cast<std::uint8_t>(std::rand() % 9);
          for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(std::rand());
        } else {
          f.id = id;
          f.dlc = 8;
          walkreach::canopen::put_i16(f.data, 2000);
          walkreach::canopen::put_i16(f.data + 4, 200);
          walkreach::canopen::put_u16(f.data + 6, sequence++);
        }
      }
      const int ok = s.send_batch(batch, n);
      if (ok > 0) {
        timespec wall{};
        clock_gettime(CLOCK_REALTIME, &wall);
        last_at = static_cast<double>(wall.tv_sec) + wall.tv_nsec * 1e-9;
        if (sent == 0) first_at = last_at;
      }
      sent += static_cast<std::uint64_t>(ok);
      owed -= n;
      if (ok < n) break;  // queue full: try again next period
    }
  }
  char sequences[32] = "-";
  if (!random && sequence != kFirstSequence)
    std::snprintf(sequences, sizeof sequences, "%u..%u", kFirstSequence, static_cast<unsigned>(sequence - 1));
  std::printf("can_flood: %llu frames in %.2f s (%.0f frames/s), %llu dropped by the sender queue; sequences %s; "
              "first frame at %.6f, last at %.6f\n",
              static_cast<unsigned long long>(sent), t - t0, static_cast<double>(sent) / (t - t0),
              static_cast<unsigned long long>(s.tx_dropped()), sequences, first_at, last_at);
  return 0;
}
