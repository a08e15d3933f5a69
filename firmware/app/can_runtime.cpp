#include "hal/linux/arg_list.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "firmware/app/can_runtime.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware/app/postures.hpp"
#include "firmware/app/slot_files.hpp"
#include "firmware/canopen/sdo_server.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/controller_node.hpp"
#include "firmware/common/latency_histogram.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/tick_loop.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "hal/socketcan/can_socket.hpp"
#include "hal/socketcan/socketcan_hal.hpp"

namespace walkreach::app {
namespace {

using canopen::CanFrame;

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

double monotonic_us() { return static_cast<double>(linux_support::monotonic_us()); }

static_assert(static_cast<int>(canopen::RejectReason::stale_sequence) ==
                  static_cast<int>(control::GoalVerdict::stale_sequence),
              "REJECT reasons 0..15 are the GoalVerdict values");

LatencyHistogram g_period;   // [us] wake-to-wake
LatencyHistogram g_compute;  // [us] wake to end of tick work
LatencyHistogram g_wake;     // [us] wake latency after the deadline is not visible here; period suffices

hal::SocketCanConfig g_config;
char g_bus_list[256];

// A/B slot images: static, 2 x 256 KiB + signature (a table is <= 256 KiB, docs/tables.md "Layout").
std::uint8_t g_slot_a[capacity::kMaxFlashImageBytes];
std::uint8_t g_slot_b[capacity::kMaxFlashImageBytes];

int split(char* list, const char** names, int max) { return linux_support::split_list(list, names, max); }

}  // namespace

int run_can(const CanRuntimeOptions& options) {
  std::snprintf(g_bus_list, sizeof g_bus_list, "%s", options.buses);
  hal::hrp2_default_bus_map(g_config);
  g_config.bus_count = split(g_bus_list, g_config.bus_names, hal::kMaxCanBuses);
  if (g_config.bus_count < 1) {
    std::fprintf(stderr, "walkreach-controller: --buses needs at least one interface\n");
    return 2;
  }
  for (int j = 0; j < g_config.joint_count; ++j) g_config.joint_bus[j] %= static_cast<std::uint8_t>(g_config.bus_count);
  g_config.heartbeat_consumer_us = options.heartbeat_timeout_ms * 1000u;
  static hal::SocketCanHal backend(g_config);

  static hal::CanSocket node_bus;
  // 256 KiB: room for an SDO sub-block (127 frames) and a few ticks of traffic; a flood
  // beyond that is dropped by the kernel rather than queued in front of the next goal.
  if (!node_bus.open(options.node_bus, nullptr, 0, 256 * 1024)) {
    std::fprintf(stderr, "walkreach-controller: cannot open node bus %s\n", options.node_bus);
    return 1;
  }

  static control::ControllerConfig config;
  config.joint_count = backend.joint_count();
  for (int i = 0; i < config.joint_count; ++i) config.velocity_limit[i] = 1.0;  // [rad/s] conservative
  static control::Controller controller;
  if (controller.configure(config) != Status::ok) return 1;

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (options.rt_priority > 0) {
    // Real-time tick loop: fixed priority, memory locked (no page faults in the loop).
    sched_param p{};
    p.sched_priority = options.rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::fprintf(stderr, "walkreach-controller: warning: no real-time priority (needs root or CAP_SYS_NICE)\n");
  }

  hal::HalStatus hs = backend.configure();
  if (hs != hal::HalStatus::ok) {
    std::fprintf(stderr, "walkreach-controller: configure failed: %s: %s\n", hal::name(hs), backend.last_error());
    return 1;
  }
  static hal::SensorFrame sensors;
  static hal::JointCommand command;
  std::uint64_t now_us = 0;
  hs = control::first_tick(backend, capacity::kControlPeriodUs, now_us, sensors);
  // A drive fault before activation is no reason to stop here: activate() runs the enable
  // sequence (fault reset included) and refuses if a drive does not reach operation enabled.
  if (hs != hal::HalStatus::ok && hs != hal::HalStatus::device_fault) {
    std::fprintf(stderr, "walkreach-controller: could not read the drives: %s: %s\n", hal::name(hs), backend.last_error());
    return 1;
  }
  hs = backend.activate();
  if (hs != hal::HalStatus::ok || controller.start(sensors) != Status::ok) {
    std::fprintf(stderr, "walkreach-controller: could not activate: %s: %s\n", hal::name(hs), backend.last_error());
    return 1;
  }
  std::printf("walkreach-controller: backend socketcan, %d drives on %d buses (%s), node bus %s\n",
              backend.joint_count(), g_config.bus_count, options.buses, options.node_bus);
  std::fflush(stdout);

  // Tables: A/B slots in --state-dir, verified against --public-key and --model-hash.
  static SlotFiles files;
  static canopen::TableSlots slots;
  static canopen::SdoServer sdo;
  std::uint8_t key[32] = {};
  const bool flashing = options.state_dir != nullptr;
  if (flashing) {
    if (options.public_key == nullptr) {
      std::fprintf(stderr, "walkreach-controller: --state-dir needs --public-key (64 hex digits or a file)\n");
      return 2;
    }
    if (!load_public_key_or_report(options.public_key, key)) return 2;  // small order, non-canonical, ...
    if (!files.open(options.state_dir)) {
      std::fprintf(stderr, "walkreach-controller: %s: %s\n", options.state_dir, files.error());
      return 1;
    }
  }
  const canopen::SlotBuffers buffers{{g_slot_a, g_slot_b}, capacity::kMaxFlashImageBytes};
  if (flashing) {
    // The slot pair holds the primitive table (docs/can.md "Flashing a table").
    if (slots.init(buffers, tables::TableKind::primitives, key, options.model_hash, &files) !=
        canopen::FlashStatus::idle) {
      std::fprintf(stderr, "walkreach-controller: public key refused: %s\n", canopen::name(slots.key_status()));
      return 2;
    }
    if (slots.restore(files.load(buffers)) == canopen::FlashStatus::activated)
      std::printf("active table: slot %c, generation %u, crc32 %08x, %u bytes\n", slots.active_slot() == 0 ? 'A' : 'B',
                  slots.active_generation(), slots.active_crc(), slots.active_table()->header().total_size);
    else
      std::printf("active table: none\n");
    sdo.init(canopen::kControllerNodeId, &slots, options.sdo_timeout_ms * 1000u);
  }
  std::uint32_t flash_events = slots.events();
  double flash_started = 0.0;

  static canopen::ControllerNode node;
  node.configure(canopen::ControllerNodeConfig{}, now_us);
  canopen::RobotFault fault = canopen::RobotFault::none;
  std::uint8_t fault_node = 0;
  canopen::FlashReport flash{};
  std::uint64_t node_tx_dropped = 0;

  const std::uint64_t ticks =
      options.seconds > 0.0 ? static_cast<std::uint64_t>(options.seconds * 1e6 / capacity::kControlPeriodUs) : ~0ull;
  double last_wake = monotonic_us();
  const double started = last_wake;
  std::uint32_t hal_errors = 0;
  std::uint32_t last_period_us = 0;
  // The tick loop of every backend (firmware/control/tick_loop.hpp). This backend's own
  // work is in the hooks: a signal ends the loop before the next wait; after the read, the
  // drive faults, the node bus (goals, commands, flashing) and the controller's tick; after
  // the write, STATUS, TELEMETRY and FLASH to the node bus.
  double wake = 0.0;
  auto before_wait = [&](std::uint64_t) { return g_stop == 0; };
  auto on_wake = [&](const control::TickTime& tt, hal::HalStatus) {
    // A late tick (deadline_missed) is counted by the backend and reported below.
    wake = monotonic_us();
    if (tt.index > 0) {
      g_period.add(wake - last_wake);
      last_period_us = static_cast<std::uint32_t>(wake - last_wake);
    }
    last_wake = wake;
    return true;
  };
  auto control_tick = [&](const control::TickTime& tt, hal::HalStatus read, const hal::SensorFrame&,
                          hal::JointCommand&) {
    const std::uint64_t k = tt.index;
    const std::uint32_t dt_us = tt.dt_us;
    hs = read;
    if (hs == hal::HalStatus::device_fault && fault == canopen::RobotFault::none) {
      fault = backend.fault();
      fault_node = backend.fault_node();
      controller.stop();  // controlled stop of the whole robot: every joint holds
      node.status_event();
      std::printf("controlled stop at tick %llu: %s, node %u\n", static_cast<unsigned long long>(k),
                  canopen::name(fault), fault_node);
      std::fflush(stdout);
    } else if (hs != hal::HalStatus::ok && hs != hal::HalStatus::device_fault) {
      ++hal_errors;
    }

    // The node bus: bounded work per tick; a flood waits in the socket queue.
    // At most two recvmmsg of 64 frames per tick: 25,600 frames/s are handled, a faster
    // flood is dropped by the kernel queue (256 KiB).
    CanFrame frames[2 * hal::CanSocket::kBatch];
    int received = node_bus.receive_batch(frames, hal::CanSocket::kBatch);
    if (received == hal::CanSocket::kBatch)
      received += node_bus.receive_batch(frames + received, hal::CanSocket::kBatch);
    for (int n = 0; n < received; ++n) {
      const CanFrame& frame = frames[n];
      const canopen::NodeAction action = node.on_frame(frame, now_us);
      using Kind = canopen::NodeAction::Kind;
      if (action.kind == Kind::goal) {
        const control::GoalVerdict verdict = controller.submit_goal(action.goal);
        node.report_verdict(static_cast<canopen::RejectReason>(verdict), frame, action.goal.sequence);
        if (verdict == control::GoalVerdict::accepted && node.goals_accepted() <= 8)  // log the first few only
          std::printf("goal %u accepted: distance %.3f m, lateral %.3f m, depth %.3f m\n", action.goal.sequence,
                      action.goal.drawer_distance_m, action.goal.lateral_offset_m, action.goal.object_depth_m);
      } else if (action.kind == Kind::command) {
        canopen::RejectReason verdict = canopen::RejectReason::accepted;
        if (action.command == canopen::NodeCommand::posture) {
          if (action.argument >= canopen::kPostureCount) {
            verdict = canopen::RejectReason::bad_argument;
          } else {
            double q[model::kHrp2JointCount];
            posture_targets(static_cast<canopen::PostureId>(action.argument), q);
            if (controller.request_posture(q, 2.0) != Status::ok) verdict = canopen::RejectReason::not_ready;
            else
              std::printf("posture %s started\n", canopen::name(static_cast<canopen::PostureId>(action.argument)));
          }
        } else if (action.command == canopen::NodeCommand::stop) {
          controller.stop();
          if (fault == canopen::RobotFault::none) fault = canopen::RobotFault::stop_commanded;
        } else if (action.command == canopen::NodeCommand::resume) {
          if (backend.clear_fault() == hal::HalStatus::ok && controller.start(sensors) == Status::ok) {
            fault = canopen::RobotFault::none;
            fault_node = 0;
          } else {
            verdict = canopen::RejectReason::not_ready;
          }
        }
        node.report_verdict(verdict, frame, 0xFFFF);
      } else if (action.kind == Kind::sdo) {
        CanFrame response;
        if (!flashing) {
          node.reject(canopen::RejectReason::unknown_id, frame);
        } else {
          if (!sdo.busy() && flash_started == 0.0) flash_started = monotonic_us();
          if (sdo.on_request(frame, now_us, response) && !node_bus.send(response)) ++node_tx_dropped;
        }
      }
    }
    if (flashing) {
      CanFrame response;
      if (sdo.process(now_us, response) && !node_bus.send(response)) ++node_tx_dropped;  // SDO timeout
      slots.process();  // bounded: one verification step per tick
      if (slots.events() != flash_events) {
        flash_events = slots.events();
        node.flash_event();
        node.status_event();
        const canopen::FlashStatus fs = slots.status();
        if (fs == canopen::FlashStatus::activated) {
          std::printf("table activated: slot %c, generation %u, crc32 %08x, %u bytes, %.0f ms after the first SDO frame\n",
                      slots.active_slot() == 0 ? 'A' : 'B', slots.active_generation(), slots.active_crc(),
                      slots.active_table()->header().total_size, (monotonic_us() - flash_started) * 1e-3);
        } else if (fs != canopen::FlashStatus::receiving && fs != canopen::FlashStatus::received &&
                   fs != canopen::FlashStatus::verifying && fs != canopen::FlashStatus::persisting) {
          std::printf("flash refused: %s (%s); active table unchanged\n", canopen::name(fs),
                      tables::name(slots.detail()));
        }
        if (fs != canopen::FlashStatus::receiving && fs != canopen::FlashStatus::received &&
            fs != canopen::FlashStatus::verifying && fs != canopen::FlashStatus::persisting)
          flash_started = 0.0;
        std::fflush(stdout);
      }
    }

    // The tick always writes a finite command (the held posture on bad sensors); a sensor
    // fault is counted in telemetry().sensor_faults.
    static_cast<void>(controller.tick(sensors, now_us, dt_us, command));
    return true;
  };
  auto on_written = [&](const control::TickTime&, hal::HalStatus) {

    const control::ControllerTelemetry& t = controller.telemetry();
    canopen::NodeStatus status;
    status.state = static_cast<std::uint8_t>(t.state);
    status.fault = fault;
    status.fault_node = fault_node;
    status.goal_sequence = t.goal.sequence;
    status.flags = static_cast<std::uint8_t>((t.has_goal ? canopen::kFlagHasGoal : 0) |
                                             (t.state == control::ControllerState::moving ? canopen::kFlagPostureMoving : 0) |
                                             (slots.active_slot() >= 0 ? canopen::kFlagTableActive : 0) |
                                             (slots.active_slot() == 1 ? canopen::kFlagSlotB : 0) |
                                             (slots.busy() ? canopen::kFlagFlashBusy : 0));
    flash.status = static_cast<std::uint8_t>(slots.status());
    flash.detail = static_cast<std::uint8_t>(slots.detail());
    flash.active_slot = static_cast<std::uint8_t>(slots.active_slot());
    flash.generation = static_cast<std::uint8_t>(slots.active_generation());
    flash.active_crc = slots.active_crc();
    canopen::NodeTelemetry telemetry;
    telemetry.tick_period_us = static_cast<std::uint16_t>(last_period_us > 65535 ? 65535 : last_period_us);
    telemetry.late_ticks = static_cast<std::uint16_t>(backend.late_ticks() > 65535 ? 65535 : backend.late_ticks());
    CanFrame out[6];
    const int n_out = node.process(now_us, status, telemetry, flash, out, 6);
    for (int i = 0; i < n_out; ++i)
      if (!node_bus.send(out[i])) ++node_tx_dropped;
    g_compute.add(monotonic_us() - wake);
    return true;
  };
  auto hooks = control::callable_hooks(before_wait, on_wake, control_tick, on_written);
  const control::TickLoopResult loop = control::run_ticks(backend, ticks, now_us, sensors, command, hooks);
  // read errors are counted by the control hook (a drive fault is a stop, not an error)
  hal_errors += loop.wait_errors + loop.write_errors;
  const double elapsed_s = (monotonic_us() - started) * 1e-6;
  hs = backend.deactivate();
  if (hs != hal::HalStatus::ok)
    std::fprintf(stderr, "walkreach-controller: deactivate failed: %s: %s\n", hal::name(hs), backend.last_error());

  const control::ControllerTelemetry& t = controller.telemetry();
  std::printf("state %s after %u ticks, HAL errors %u, late ticks (>1 ms) %u, missed deadlines %u\n",
              control::name(t.state), t.tick, hal_errors, backend.late_ticks(), backend.missed_deadlines());
  std::printf("tick compute [us]: median %.0f  p99 %.0f  max %.1f\n", g_compute.percentile(0.5),
              g_compute.percentile(0.99), g_compute.max());
  std::printf("tick period  [us]: median %.0f  p99 %.0f  p999 %.0f  max %.1f  over 6 ms %llu of %llu  (target %u)\n",
              g_period.percentile(0.5), g_period.percentile(0.99), g_period.percentile(0.999), g_period.max(),
              static_cast<unsigned long long>(g_period.count_above(6000.0)),
              static_cast<unsigned long long>(g_period.count()), capacity::kControlPeriodUs);
  std::printf("node bus: %u frames received, %u rejected, %u goals accepted, %llu tx dropped, %u dropped by the kernel "
              "queue (flood)\n",
              node.frames_received(), node.rejects(), node.goals_accepted(),
              static_cast<unsigned long long>(node_tx_dropped + node_bus.tx_dropped()), node_bus.rx_overflow());
  const hal::ShutdownDrain drained = backend.shutdown();
  std::printf("shutdown: %s after %.0f ms of draining\n",
              drained.drives_stopped ? "every drive heard reported NMT stopped" : "not every drive reported stopped",
              static_cast<double>(drained.waited_us) * 1e-3);
  for (int b = 0; b < g_config.bus_count; ++b) {
    const hal::BusCounters c = backend.bus_counters(b);
    int drives = 0;
    for (int j = 0; j < g_config.joint_count; ++j) drives += g_config.joint_bus[j] == b;
    canopen::BusTraffic traffic;
    traffic.drives = static_cast<std::uint32_t>(drives);
    std::printf("bus %s: %d drives, tx %llu rx %llu frames, tx dropped %llu, rx overflow %u, "
                "measured load %.1f %%, worst-case computed %.1f %%\n",
                g_config.bus_names[b], drives, static_cast<unsigned long long>(c.tx_frames),
                static_cast<unsigned long long>(c.rx_frames), static_cast<unsigned long long>(c.tx_dropped),
                c.rx_overflow, 100.0 * static_cast<double>(c.tx_bits + c.rx_bits) / (elapsed_s * 1e6),
                100.0 * canopen::worst_case_load(traffic));
  }
  std::printf("sync %llu, rpdo sent %llu (send dropped %llu), tpdo received %llu\n",
              static_cast<unsigned long long>(backend.sync_count()),
              static_cast<unsigned long long>(backend.rpdo_sent_total()),
              static_cast<unsigned long long>(backend.rpdo_send_dropped_total()),
              static_cast<unsigned long long>(backend.tpdo_received_total()));
  std::fflush(stdout);
  return hal_errors == 0 ? 0 : 1;
}

}  // namespace walkreach::app
