// walkreach monitor: a live terminal view of the controller node: state, fault, goal,
// last rejected frame with its reason, ZMP and tick timing, table slots, heartbeat.
#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "host/can/can_tools.hpp"
#include "host/cli/command.hpp"

using namespace walkreach;

namespace {

const char* state_name(std::uint8_t s) {
  return s <= static_cast<std::uint8_t>(canopen::NodeState::returning) ? canopen::name(static_cast<canopen::NodeState>(s))
                                                                        : "unknown";
}

std::string mm(std::int16_t decimm) {
  if (decimm == canopen::kNotANumber16) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%+.1f mm", decimm * 0.1);
  return b;
}

int monitor(const std::string& bus_name, double seconds, bool plain) {
  host::HostBus bus(bus_name);
  canopen::NodeStatus status{};
  canopen::NodeTelemetry telemetry{};
  canopen::FlashReport flash{};
  canopen::RejectReport reject{};
  bool have_status = false, have_reject = false, have_telemetry = false, have_flash = false;
  double last_heartbeat = 0, last_status = 0, last_draw = 0;
  unsigned long frames = 0;
  const double started = host::now_s();
  for (;;) {
    const double t = host::now_s();
    if (seconds > 0 && t - started > seconds) break;
    canopen::CanFrame f;
    if (bus.receive(f, 0.05)) {
      ++frames;
      if (canopen::decode_status(f, status) == canopen::FrameStatus::ok) have_status = true, last_status = t;
      else if (canopen::decode_reject(f, reject) == canopen::FrameStatus::ok) {
        have_reject = true;
        if (plain)
          std::printf("%8.3f REJECT %s id 0x%03x dlc %u seq %u (total %u)\n", t - started, canopen::name(reject.reason),
                      reject.can_id, reject.dlc, reject.sequence, reject.total);
      } else if (canopen::decode_telemetry(f, telemetry) == canopen::FrameStatus::ok) have_telemetry = true;
      else if (canopen::decode_flash(f, flash) == canopen::FrameStatus::ok) have_flash = true;
      else if (f.id == canopen::kControllerHeartbeat) last_heartbeat = t;
    }
    if (t - last_draw < (plain ? 1.0 : 0.2)) continue;
    last_draw = t;
    char line[6][200];
    std::snprintf(line[0], sizeof line[0], "controller  %s  step %u  fault %s%s  goal %u%s  posture %s  heartbeat %s",
                  have_status ? state_name(status.state) : "(no STATUS yet)", status.step_index,
                  canopen::name(status.fault),
                  status.fault_node ? (" (node " + std::to_string(status.fault_node) + ")").c_str() : "",
                  status.goal_sequence, (status.flags & canopen::kFlagHasGoal) ? "" : " (none)",
                  (status.flags & canopen::kFlagPostureMoving) ? "moving" : "held",
                  last_heartbeat > 0 && t - last_heartbeat < 0.5 ? "ok" : "MISSING");
    std::snprintf(line[1], sizeof line[1], "telemetry   ZMP x %s y %s   tick %u us   late ticks %u%s",
                  mm(telemetry.zmp_x_decimm).c_str(), mm(telemetry.zmp_y_decimm).c_str(), telemetry.tick_period_us,
                  telemetry.late_ticks, have_telemetry ? "" : "  (no TELEMETRY yet)");
    if (have_reject)
      std::snprintf(line[2], sizeof line[2], "last reject %s: id 0x%03x dlc %u seq %s   (%u rejected in all)",
                    canopen::name(reject.reason), reject.can_id, reject.dlc,
                    reject.sequence == 0xFFFF ? "-" : std::to_string(reject.sequence).c_str(), reject.total);
    else
      std::snprintf(line[2], sizeof line[2], "last reject none");
    if (have_flash)
      std::snprintf(line[3], sizeof line[3], "table       %s  slot %s  generation %u  crc32 %08x  last flash %s (%s)",
                    (status.flags & canopen::kFlagTableActive) ? "active" : "none",
                    flash.active_slot == 0 ? "A" : flash.active_slot == 1 ? "B" : "-", flash.generation,
                    flash.active_crc, canopen::name(static_cast<canopen::FlashStatus>(flash.status)),
                    tables::name(static_cast<tables::TableStatus>(flash.detail)));
    else
      std::snprintf(line[3], sizeof line[3], "table       (no FLASH frame yet)");
    std::snprintf(line[4], sizeof line[4], "bus         %s  %lu frames seen  STATUS %.1f s ago", bus_name.c_str(),
                  frames, last_status > 0 ? t - last_status : NAN);
    if (plain) {
      std::printf("%8.3f %s\n%8s %s\n%8s %s\n%8s %s\n", t - started, line[0], "", line[1], "", line[2], "", line[3]);
    } else {
      std::printf("\033[H\033[2J");
      for (int i = 0; i < 5; ++i) std::printf("%s\n", line[i]);
      std::printf("\n(Ctrl-C to quit)\n");
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

WALKREACH_COMMAND(can_monitor, "monitor", "live view of the controller's CAN frames") {
  struct Options {
    std::string bus;
    double seconds = 0.0;
    bool plain = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--bus", o->bus, "CAN interface, e.g. vcan0")->required();
  cli::add_number(app, "--seconds", o->seconds, "stop after this many seconds (0: run until Ctrl-C)");
  app.add_flag("--plain", o->plain, "one block of lines per second instead of a redrawn screen (for logs)");
  return [o] { return monitor(o->bus, o->seconds, o->plain); };
}
