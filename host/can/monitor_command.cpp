// walkreach monitor: a live terminal view of the controller node: state, fault, goal,
// last rejected frame with its reason, ZMP and tick timing, table slots, heartbeat.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <regex>
#include <fstream>
#include <string>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "host/can/can_tools.hpp"
#include "host/can/dbc.hpp"
#include "host/cli/command.hpp"
#include "host/common/csv_writer.hpp"
#include "host/common/plot_script.hpp"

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
  canopen::FlashReport flash[2]{};  // by program: [0] the primitive table (1), [1] the model table (2)
  canopen::RejectReport reject{};
  bool have_status = false, have_reject = false, have_telemetry = false, have_flash[2] = {false, false};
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
      else if (canopen::FlashReport r; canopen::decode_flash(f, r) == canopen::FrameStatus::ok) {
        const int k = r.program == 2 ? 1 : 0;
        flash[k] = r, have_flash[k] = true;
      }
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
    // one line per program: the primitive table, and the model table once it is reported
    static const char* const kTableLabel[2] = {"table      ", "model table"};
    static const std::uint8_t kActiveFlag[2] = {canopen::kFlagTableActive, canopen::kFlagModelActive};
    for (int k = 0; k < 2; ++k) {
      char* out = line[k == 0 ? 3 : 5];
      if (have_flash[k])
        std::snprintf(out, sizeof line[0], "%s %s  slot %s  generation %u  crc32 %08x  last flash %s (%s)", kTableLabel[k],
                      (status.flags & kActiveFlag[k]) ? "active" : "none",
                      flash[k].active_slot == 0 ? "A" : flash[k].active_slot == 1 ? "B" : "-", flash[k].generation,
                      flash[k].active_crc, canopen::name(static_cast<canopen::FlashStatus>(flash[k].status)),
                      tables::name(static_cast<tables::TableStatus>(flash[k].detail)));
      else
        std::snprintf(out, sizeof line[0], "%s (no FLASH frame yet)", kTableLabel[k]);
    }
    std::snprintf(line[4], sizeof line[4], "bus         %s  %lu frames seen  STATUS %.1f s ago", bus_name.c_str(),
                  frames, last_status > 0 ? t - last_status : NAN);
    if (plain) {
      std::printf("%8.3f %s\n%8s %s\n%8s %s\n%8s %s\n", t - started, line[0], "", line[1], "", line[2], "", line[3]);
      if (have_flash[1]) std::printf("%8s %s\n", "", line[5]);
    } else {
      std::printf("\033[H\033[2J");
      for (int i : {0, 1, 2, 3, 5, 4}) std::printf("%s\n", line[i]);
      std::printf("\n(Ctrl-C to quit)\n");
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

// --replay: a `candump -L` log decoded with the project's DBC files, one line per frame:
// time since the first frame, interface, id, message and signals (docs/can.md "Host tools").
// Frames on the node bus are read with docs/walkreach.dbc, the others with
// docs/walkreach_drives.dbc (the networks reuse ids: 0x190 is STATUS on the node bus and a
// drive's TPDO1 on a drive bus). With `plots_dir`, every decoded signal also goes to
// DIR/replay.csv (one row per signal: time_s, bus, id, message, signal, value, label; the
// label is the DBC's name for the raw value: a state's or a reason's name, or
// not_available / not_a_number, and then the value is no measurement) and
// host/can/plot_replay.py draws DIR/replay.png from it.
int replay(const std::string& path, const std::string& dbc_dir, const std::string& node_bus,
           const std::string& plots_dir) {
  const host::Dbc node = host::read_dbc(dbc_dir + "/walkreach.dbc");
  const host::Dbc drives = host::read_dbc(dbc_dir + "/walkreach_drives.dbc");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::regex line_re(R"(^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#(R|[0-9A-Fa-f]*)\s*$)");
  std::unique_ptr<host::CsvWriter> csv;
  if (!plots_dir.empty()) {
    std::filesystem::create_directories(plots_dir);
    csv = std::make_unique<host::CsvWriter>(plots_dir + "/replay.csv",
                                            std::vector<std::string>{"time_s", "bus", "id", "message", "signal", "value", "label"},
                                            std::vector<std::string>{"walkreach monitor --replay " + path});
  }
  std::vector<host::DecodedSignal> signals;
  std::string line;
  long long first = -1;  // whole seconds of the first frame: times are kept as offsets from it, since
                         // an epoch time in one double keeps only ~0.2 us
  int frames = 0, unreadable = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    std::smatch m;
    if (!std::regex_match(line, m, line_re) || (m[4] != "R" && m[4].length() % 2 != 0) || m[4].length() > 16) {
      std::printf("line %d: not a candump -L frame: %s\n", number, line.c_str());
      ++unreadable;
      continue;
    }
    const std::string stamp = m[1];
    const std::size_t point = stamp.find('.');
    const long long seconds = std::stoll(stamp.substr(0, point));
    if (first < 0) first = seconds;
    const double since_first = static_cast<double>(seconds - first) + std::stod("0" + stamp.substr(point));
    canopen::CanFrame f;
    f.id = static_cast<std::uint32_t>(std::stoul(m[3], nullptr, 16));
    f.extended = m[3].length() == 8;
    f.remote = m[4] == "R";
    const std::string data = f.remote ? std::string() : m[4].str();
    f.dlc = static_cast<std::uint8_t>(data.size() / 2);
    for (std::size_t i = 0; i < data.size() / 2; ++i) f.data[i] = static_cast<std::uint8_t>(std::stoul(data.substr(2 * i, 2), nullptr, 16));
    const std::string text = f.extended ? "extended frame" : f.remote ? "remote frame" : host::decode_frame(m[2] == node_bus ? node : drives, f);
    std::printf("%10.6f %-6s 0x%03X %s\n", since_first, m[2].str().c_str(), f.id, text.c_str());
    ++frames;
    if (csv && !f.extended && !f.remote) {
      const host::DbcMessage* msg = host::decode_signals(m[2] == node_bus ? node : drives, f, signals);
      for (const host::DecodedSignal& d : signals) {
        csv->cell(since_first).cell(m[2].str()).cell(static_cast<long long>(f.id)).cell(msg->name).cell(d.signal->name);
        csv->cell(d.value).cell(d.label != nullptr ? *d.label : std::string());
        csv->end_row();
      }
    }
  }
  std::printf("%d frames, %d unreadable lines\n", frames, unreadable);
  if (csv) {
    csv->close();
    const host::PlotResult plotted = host::run_plot_script("host/can/plot_replay.py", plots_dir, true);
    std::printf("decoded signals: %s/replay.csv; plot: %s\n", plots_dir.c_str(),
                plotted == host::PlotResult::written ? (plots_dir + "/replay.png").c_str() : host::name(plotted));
    if (plotted == host::PlotResult::failed) return 1;
  }
  return unreadable == 0 ? 0 : 1;
}

WALKREACH_COMMAND(can_monitor, "monitor", "live view of the controller's CAN frames, or a candump log decoded") {
  struct Options {
    std::string bus, replay, dbc_dir = WALKREACH_SOURCE_DIR "/docs", node_bus = "vcan4", plots;
    double seconds = 0.0;
    bool plain = false;
  };
  auto o = std::make_shared<Options>();
  auto* bus = app.add_option("--bus", o->bus, "CAN interface, e.g. vcan0");
  auto* replay_opt = app.add_option("--replay", o->replay, "decode this candump -L log instead of a live bus");
  bus->excludes(replay_opt);
  app.add_option("--dbc-dir", o->dbc_dir, "with --replay: the folder of walkreach.dbc and walkreach_drives.dbc")
      ->needs(replay_opt);
  app.add_option("--node-bus", o->node_bus, "with --replay: the interface of the node bus (the others are drive buses)")
      ->needs(replay_opt);
  app.add_option("--plots", o->plots, "with --replay: write DIR/replay.csv (every decoded signal) and DIR/replay.png")
      ->needs(replay_opt);
  cli::add_number(app, "--seconds", o->seconds, "stop after this many seconds (0: run until Ctrl-C)");
  app.add_flag("--plain", o->plain, "one block of lines per second instead of a redrawn screen (for logs)");
  return [o] {
    if (!o->replay.empty()) return replay(o->replay, o->dbc_dir, o->node_bus, o->plots);
    if (o->bus.empty()) throw cli::UsageError{"give --bus (live) or --replay FILE"};
    return monitor(o->bus, o->seconds, o->plain);
  };
}
