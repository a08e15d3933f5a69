#include "hal/linux/arg_list.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/heap_counter.hpp"
#include "hal/linux/realtime.hpp"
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
#include "firmware/canopen/program_dictionary.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/sensor_pdo.hpp"
#include "firmware/canopen/controller_node.hpp"
#include "firmware/common/latency_histogram.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/walking.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/primitives/primitive_model.hpp"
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

// ---- the walk over CAN (docs/can.md "The walk over CAN") ---------------------------------
// Both tables from the A/B slots: the model table (CiA 302-3 program 2) and the primitive
// table (program 1); the walking controller of the simulation (firmware/control/walking.hpp),
// with walkreach sim's defaults. Static: no heap, nothing on the stack.
std::uint8_t g_model_slot_a[capacity::kMaxFlashImageBytes];
std::uint8_t g_model_slot_b[capacity::kMaxFlashImageBytes];
model::Model g_model;
primitives::PrimitiveModel g_primitives;
tables::TableView g_primitive_view;
control::WalkingModel g_walk_model;
control::WalkingData g_walk;
// The content checks' scratch: a candidate table is loaded here before it may become active,
// so that a table the firmware cannot use never replaces one it can.
model::Model g_model_check;
primitives::PrimitiveModel g_primitives_check;
tables::TableView g_primitive_view_check;

// The model pair's content check: the table loads into the firmware's Model.
bool model_loads(const std::uint8_t*, const tables::TableView& table, void*) {
  model::ModelLoadError error;
  const model::ModelStatus ms = model::load_model(table, g_model_check, &error);
  if (ms != model::ModelStatus::ok) std::printf("model table refused by the model loader: %s\n", model::name(ms));
  return ms == model::ModelStatus::ok;
}

// The primitive pair's content check (when walking): the table binds as primitives of the
// robot model the pair holds tables for (`context`: that model hash).
bool primitives_load(const std::uint8_t* image, const tables::TableView& table, void* context) {
  const std::uint64_t model_hash = *static_cast<const std::uint64_t*>(context);
  tables::TableStatus ts = tables::TableStatus::ok;
  const primitives::PrimitiveStatus ps = primitives::load_primitive_table(
      image, table.header().total_size, model_hash, g_primitive_view_check, g_primitives_check, &ts);
  if (ps != primitives::PrimitiveStatus::ok)
    std::printf("primitive table refused by the primitive loader: %s (%s)\n", primitives::name(ps), tables::name(ts));
  return ps == primitives::PrimitiveStatus::ok;
}

// The walking controller's configuration: walkreach sim's defaults (host/sim/sim_command.cpp:
// the dynamic filter on the legs, docs/control.md "Filter mode of the walk").
control::WalkingConfig walking_config() {
  control::WalkingConfig c;
  c.filter.mode = filter::FilterMode::legs;
  return c;
}

// Binds the walking controller to the active model and primitive tables. Returns false,
// with the reason printed, when either is missing or refused.
bool bind_walking(const canopen::TableSlots& model_slots, const canopen::TableSlots& slots,
                  const std::uint8_t* slot_images[2]) {
  g_walk_model.valid = false;
  const tables::TableView* model_table = model_slots.active_table();
  if (model_table == nullptr) {
    std::printf("walk: no model table (program 2): goals are refused (not_ready)\n");
    return false;
  }
  model::ModelLoadError error;
  const model::ModelStatus ms = model::load_model(*model_table, g_model, &error);
  if (ms != model::ModelStatus::ok) {
    std::printf("walk: model table refused: %s\n", model::name(ms));
    return false;
  }
  const std::uint64_t model_hash = model_table->header().model_hash;
  const tables::TableView* active = slots.active_table();
  if (active == nullptr) {
    std::printf("walk: no primitive table (program 1) for model %016llx: goals are refused (not_ready)\n",
                static_cast<unsigned long long>(model_hash));
    return false;
  }
  const std::uint8_t* image = slot_images[slots.active_slot()];
  tables::TableStatus ts = tables::TableStatus::ok;
  const primitives::PrimitiveStatus ps = primitives::load_primitive_table(image, active->header().total_size, model_hash,
                                                                          g_primitive_view, g_primitives, &ts);
  if (ps != primitives::PrimitiveStatus::ok) {
    std::printf("walk: primitive table of slot %c refused for model %016llx: %s (%s)\n",
                slots.active_slot() == 0 ? 'A' : 'B', static_cast<unsigned long long>(model_hash),
                primitives::name(ps), tables::name(ts));
    return false;
  }
  const Status st = control::init_model(walking_config(), g_model, g_primitives, g_walk_model);
  if (st != Status::ok) {
    std::printf("walk: walking controller refused its model: %s\n", name(st));
    return false;
  }
  std::printf("walk: bound to the model table of slot %c (%d joints, model %016llx) and the primitive table of slot %c\n",
              model_slots.active_slot() == 0 ? 'A' : 'B', g_model.n_joints, static_cast<unsigned long long>(model_hash),
              slots.active_slot() == 0 ? 'A' : 'B');
  return true;
}

canopen::RejectReason reject_reason(control::GoalRefusal r, control::GoalVerdict verdict) {
  switch (r) {
    case control::GoalRefusal::none: return canopen::RejectReason::accepted;
    case control::GoalRefusal::invalid: return static_cast<canopen::RejectReason>(verdict);
    case control::GoalRefusal::behind: return canopen::RejectReason::goal_behind;
    case control::GoalRefusal::unreachable: return canopen::RejectReason::goal_unreachable;
    case control::GoalRefusal::not_ready: return canopen::RejectReason::not_ready;
    case control::GoalRefusal::busy: return canopen::RejectReason::busy;
  }
  return canopen::RejectReason::not_ready;
}

canopen::NodeState node_state(control::WalkState s) {
  switch (s) {
    case control::WalkState::standing: return canopen::NodeState::standing;
    case control::WalkState::walking: return canopen::NodeState::walking;
    case control::WalkState::reaching: return canopen::NodeState::reaching;
    case control::WalkState::holding: return canopen::NodeState::holding;
    case control::WalkState::returning: return canopen::NodeState::returning;
    case control::WalkState::stopped: return canopen::NodeState::stopped;
  }
  return canopen::NodeState::stopped;
}

// An SDO abort (CiA 301 7.2.4.3.17) for a request the node refuses in its state.
CanFrame sdo_abort(const CanFrame& request, std::uint32_t code) {
  CanFrame f;
  f.id = canopen::kControllerSdoTx;
  f.dlc = 8;
  f.data[0] = 0x80;
  f.data[1] = request.data[1], f.data[2] = request.data[2], f.data[3] = request.data[3];
  canopen::put_u32(f.data + 4, code);
  return f;
}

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
  for (std::uint8_t& b : g_config.sensor_bus) b %= static_cast<std::uint8_t>(g_config.bus_count);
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
    // Real-time tick loop: fixed priority, memory locked and touched (no page faults in the loop).
    const linux_support::RealtimeStatus rt = linux_support::enter_realtime(options.rt_priority);
    if (rt != linux_support::RealtimeStatus::ok)
      std::fprintf(stderr, "walkreach-controller: warning: no real-time set-up (%s; needs root or CAP_SYS_NICE)\n",
                   linux_support::name(rt));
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

  // Tables: two A/B slot pairs in --state-dir (docs/can.md "Flashing a table"): the model
  // table (program 2, files model-*) and the primitive table (program 1), verified against
  // --public-key; one SDO server routes to both by sub-index.
  static SlotFiles files, model_files;
  static canopen::TableSlots slots, model_slots;
  static canopen::ProgramDictionary programs;
  static canopen::SdoServer sdo;
  std::uint8_t key[32] = {};
  const bool flashing = options.state_dir != nullptr;
  // The walk (docs/can.md "The walk over CAN"): both tables from the slots.
  const bool walking_mode = options.walk;
  if (walking_mode && !flashing) {
    std::fprintf(stderr, "walkreach-controller: --walk needs --state-dir (the tables come from the A/B slots)\n");
    return 2;
  }
  if (flashing) {
    if (options.public_key == nullptr) {
      std::fprintf(stderr, "walkreach-controller: --state-dir needs --public-key (64 hex digits or a file)\n");
      return 2;
    }
    if (!load_public_key_or_report(options.public_key, key)) return 2;  // small order, non-canonical, ...
    if (!files.open(options.state_dir) || !model_files.open(options.state_dir, "model-")) {
      std::fprintf(stderr, "walkreach-controller: %s: %s\n", options.state_dir,
                   *files.error() != '\0' ? files.error() : model_files.error());
      return 1;
    }
  }
  // The primitive tables must be made for the active model table's robot; with none, for
  // --model-hash (0: none is accepted until a model table is active).
  static std::uint64_t primitive_model_hash = options.model_hash;
  const canopen::SlotBuffers buffers{{g_slot_a, g_slot_b}, capacity::kMaxFlashImageBytes};
  const canopen::SlotBuffers model_buffers{{g_model_slot_a, g_model_slot_b}, capacity::kMaxFlashImageBytes};
  auto report_active = [](const char* what, const canopen::TableSlots& pair) {
    if (pair.active_slot() >= 0)
      std::printf("active %s table: slot %c, generation %u, crc32 %08x, %u bytes, model %016llx\n", what,
                  pair.active_slot() == 0 ? 'A' : 'B', pair.active_generation(), pair.active_crc(),
                  pair.active_table()->header().total_size,
                  static_cast<unsigned long long>(pair.active_table()->header().model_hash));
    else
      std::printf("active %s table: none\n", what);
  };
  if (flashing) {
    if (model_slots.init(model_buffers, tables::TableKind::model, key, options.model_hash, &model_files) !=
        canopen::FlashStatus::idle) {
      std::fprintf(stderr, "walkreach-controller: public key refused: %s\n", canopen::name(model_slots.key_status()));
      return 2;
    }
    model_slots.set_content_check(&model_loads, nullptr);
    static_cast<void>(model_slots.restore(model_files.load(model_buffers)));
    report_active("model", model_slots);
    if (model_slots.active_table() != nullptr) primitive_model_hash = model_slots.active_table()->header().model_hash;
    static_cast<void>(slots.init(buffers, tables::TableKind::primitives, key, primitive_model_hash, &files));
    if (walking_mode) slots.set_content_check(&primitives_load, &primitive_model_hash);
    static_cast<void>(slots.restore(files.load(buffers)));
    report_active("primitive", slots);
    if (!programs.add(&slots) || !programs.add(&model_slots)) return 1;
    sdo.init(canopen::kControllerNodeId, &programs, options.sdo_timeout_ms * 1000u);
  }
  const std::uint8_t* slot_images[2] = {g_slot_a, g_slot_b};
  bool walk_bound = walking_mode && bind_walking(model_slots, slots, slot_images);
  bool walk_owner = false;     // the walking controller commands the joints (else the posture controller)
  bool rebind_pending = false; // a table activated mid-walk: bound at the next standing
  control::WalkState last_walk_state = control::WalkState::standing;
  bool reach_contact_reported = false;
  std::fflush(stdout);
  std::uint32_t flash_events = slots.events(), model_events = model_slots.events();
  const canopen::TableSlots* reported = &slots;  // the pair the FLASH frame reports: the last one to change
  double flash_started = 0.0;

  static canopen::ControllerNode node;
  canopen::ControllerNodeConfig node_config;
  // FLASH alternates between the two programs (each once a second), and goes out at once
  // for the program of a flash event (docs/can.md "Node bus").
  if (flashing) node_config.flash_period_us /= 2;
  node.configure(node_config, now_us);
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
      if (walk_owner) control::stop(g_walk);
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
      if (action.kind == Kind::goal && walking_mode) {
        // The walking controller takes the goal: only with a bound table, no flash in
        // progress, no stop; from the posture controller only standing in half-sitting.
        canopen::RejectReason verdict = canopen::RejectReason::not_ready;
        std::uint32_t replans_before = 0;
        if (walk_bound && !programs.busy() && fault == canopen::RobotFault::none) {
          if (!walk_owner) {
            double worst = 0.0;
            for (int j = 0; j < model::kHrp2JointCount; ++j)
              worst = std::fmax(worst, std::fabs(sensors.q[j] - model::kHrp2HalfSitting[j]));
            if (controller.telemetry().state == control::ControllerState::standing && worst <= 0.02 &&
                control::start(g_walk_model, g_walk, sensors) == Status::ok) {
              walk_owner = true;
              last_walk_state = g_walk.state;
            }
          }
          if (walk_owner) {
            replans_before = g_walk.replans;
            const control::GoalRefusal refusal = control::submit_goal(g_walk_model, g_walk, action.goal);
            verdict = reject_reason(refusal, g_walk.last_verdict);  // last_verdict: set by submit_goal
          }
        }
        node.report_verdict(verdict, frame, action.goal.sequence);
        // the odometry (pelvis, odometry frame: docs/control.md "Frames") the goal is taken from
        if (verdict == canopen::RejectReason::accepted)
          std::printf("goal %u accepted: distance %.3f m, lateral %.3f m, depth %.3f m%s; odometry pelvis %.4f %.4f m, "
                      "yaw %.4f rad\n", action.goal.sequence, action.goal.drawer_distance_m, action.goal.lateral_offset_m,
                      action.goal.object_depth_m, g_walk.replans > replans_before ? " (re-plan)" : "",
                      g_walk.odometry.base_position[0], g_walk.odometry.base_position[1], g_walk.odometry.base_yaw);
        else
          std::printf("goal %u refused: %s\n", action.goal.sequence, canopen::name(verdict));
        std::fflush(stdout);
      } else if (action.kind == Kind::goal) {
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
            // The walking controller hands the joints back only while standing.
            if (walk_owner && g_walk.state == control::WalkState::standing && controller.start(sensors) == Status::ok)
              walk_owner = false;
            if (walk_owner || controller.request_posture(q, 2.0) != Status::ok) verdict = canopen::RejectReason::not_ready;
            else
              std::printf("posture %s started\n", canopen::name(static_cast<canopen::PostureId>(action.argument)));
          }
        } else if (action.command == canopen::NodeCommand::stop) {
          controller.stop();
          if (walk_owner) control::stop(g_walk);
          if (fault == canopen::RobotFault::none) fault = canopen::RobotFault::stop_commanded;
        } else if (action.command == canopen::NodeCommand::resume) {
          // only after a stop: a resume during a walk would freeze the robot in mid-step
          if (fault != canopen::RobotFault::none && backend.clear_fault() == hal::HalStatus::ok &&
              controller.start(sensors) == Status::ok) {
            fault = canopen::RobotFault::none;
            fault_node = 0;
            walk_owner = false;  // resumed on the posture controller, holding the measured posture
          } else {
            verdict = canopen::RejectReason::not_ready;
          }
        }
        node.report_verdict(verdict, frame, 0xFFFF);
      } else if (action.kind == Kind::sdo) {
        CanFrame response;
        if (!flashing) {
          node.reject(canopen::RejectReason::unknown_id, frame);
        } else if (walk_owner && g_walk.state != control::WalkState::standing && !sdo.busy()) {
          // No table download starts during a walk: the walk reads the active slot, and the
          // next download would land in the other (docs/can.md "The walk over CAN").
          if (!node_bus.send(sdo_abort(frame, 0x08000022u))) ++node_tx_dropped;  // device state
        } else {
          if (!sdo.busy() && flash_started == 0.0) flash_started = monotonic_us();
          if (sdo.on_request(frame, now_us, response) && !node_bus.send(response)) ++node_tx_dropped;
        }
      }
    }
    if (flashing) {
      CanFrame response;
      if (sdo.process(now_us, response) && !node_bus.send(response)) ++node_tx_dropped;  // SDO timeout
      // Each pair: bounded work per tick (one verification step), then its event, if any
      // (both pairs can change in one tick: a download into one while the other verifies).
      canopen::TableSlots* const pairs[2] = {&slots, &model_slots};
      std::uint32_t* const seen[2] = {&flash_events, &model_events};
      for (int p = 0; p < 2; ++p) {
        canopen::TableSlots& pair = *pairs[p];
        pair.process();
        if (pair.events() == *seen[p]) continue;
        *seen[p] = pair.events();
        reported = &pair;
        node.flash_event();
        node.status_event();
        const canopen::FlashStatus fs = pair.status();
        const bool model_pair = &pair == &model_slots;
        const char* what = model_pair ? "model" : "primitive";
        if (fs == canopen::FlashStatus::activated && model_pair) {
          // A new robot model: primitive tables are flashed for it from now on; the active
          // one is checked against it when bound.
          primitive_model_hash = model_slots.active_table()->header().model_hash;
          slots.set_model_hash(primitive_model_hash);
        }
        if (fs == canopen::FlashStatus::activated && walking_mode) {
          if (walk_owner && g_walk.state != control::WalkState::standing) {
            rebind_pending = true;
          } else {
            if (walk_owner && controller.start(sensors) == Status::ok) walk_owner = false;
            walk_bound = !walk_owner && bind_walking(model_slots, slots, slot_images);
          }
        }
        const bool in_progress = pair.busy() || fs == canopen::FlashStatus::received;
        if (fs == canopen::FlashStatus::activated) {
          std::printf("%s table activated: slot %c, generation %u, crc32 %08x, %u bytes, %.0f ms after the first SDO frame\n",
                      what, pair.active_slot() == 0 ? 'A' : 'B', pair.active_generation(), pair.active_crc(),
                      pair.active_table()->header().total_size, (monotonic_us() - flash_started) * 1e-3);
        } else if (!in_progress) {
          std::printf("%s flash refused: %s (%s); active table unchanged\n", what, canopen::name(fs),
                      tables::name(pair.detail()));
        }
        if (!in_progress) flash_started = 0.0;
        std::fflush(stdout);
      }
    }

    // The tick always writes a finite command (the held posture on bad sensors); a sensor
    // fault is counted in telemetry().sensor_faults.
    if (walk_owner) {
      static_cast<void>(control::tick(g_walk_model, g_walk, sensors, command));
      if (g_walk.fell && fault == canopen::RobotFault::none) {  // a fall: a controlled stop, reported in STATUS
        fault = canopen::RobotFault::fell;
        fault_node = 0;
        controller.stop();
        std::printf("controlled stop at tick %llu: fell, node 0 (measured tilt %.3f rad)\n",
                    static_cast<unsigned long long>(k),
                    std::hypot(g_walk.odometry.base_tilt[0], g_walk.odometry.base_tilt[1]));
        std::fflush(stdout);
      }
      if (g_walk.reach_contact && !reach_contact_reported) {  // the guarded reach stopped (docs/control.md "Reach")
        std::printf("walk: the reach stopped at a contact (the right hand %.1f mm from where it is commanded)\n",
                    1e3 * g_walk.reach_contact_deviation);
        std::fflush(stdout);
      }
      reach_contact_reported = g_walk.reach_contact;
      if (g_walk.state != last_walk_state) {
        const control::Odometry& o = g_walk.odometry;
        std::printf("walk: %s -> %s at tick %llu (steps %d, replans %u; odometry pelvis %.3f %.3f m, yaw %.3f rad)\n",
                    control::name(last_walk_state), control::name(g_walk.state), static_cast<unsigned long long>(k),
                    g_walk.steps_completed, g_walk.replans, o.base_position[0], o.base_position[1], o.base_yaw);
        std::fflush(stdout);
        last_walk_state = g_walk.state;
      }
      if (rebind_pending && g_walk.state == control::WalkState::standing) {
        rebind_pending = false;
        if (controller.start(sensors) == Status::ok) walk_owner = false;
        walk_bound = !walk_owner && bind_walking(model_slots, slots, slot_images);
      }
    } else {
      if (rebind_pending) {  // activated during a walk that a stop then ended
        rebind_pending = false;
        walk_bound = bind_walking(model_slots, slots, slot_images);
      }
      static_cast<void>(controller.tick(sensors, now_us, dt_us, command));
    }
    return true;
  };
  auto on_written = [&](const control::TickTime&, hal::HalStatus) {

    const control::ControllerTelemetry& t = controller.telemetry();
    canopen::NodeStatus status;
    status.state = walk_owner ? static_cast<std::uint8_t>(node_state(g_walk.state)) : static_cast<std::uint8_t>(t.state);
    status.fault = fault;
    status.fault_node = fault_node;
    status.goal_sequence = walk_owner ? g_walk.goal.sequence : t.goal.sequence;
    status.step_index = walk_owner ? static_cast<std::uint8_t>(g_walk.steps_completed > 255 ? 255 : g_walk.steps_completed) : 0;
    const bool has_goal = walk_owner ? g_walk.has_goal : t.has_goal;
    status.flags = static_cast<std::uint8_t>((has_goal ? canopen::kFlagHasGoal : 0) |
                                             (t.state == control::ControllerState::moving ? canopen::kFlagPostureMoving : 0) |
                                             (slots.active_slot() >= 0 ? canopen::kFlagTableActive : 0) |
                                             (slots.active_slot() == 1 ? canopen::kFlagSlotB : 0) |
                                             (programs.busy() ? canopen::kFlagFlashBusy : 0) |
                                             (model_slots.active_slot() >= 0 ? canopen::kFlagModelActive : 0));
    flash.status = static_cast<std::uint8_t>(reported->status());
    flash.detail = static_cast<std::uint8_t>(reported->detail());
    flash.active_slot = static_cast<std::uint8_t>(reported->active_slot());
    flash.generation = static_cast<std::uint8_t>(reported->active_generation());
    flash.active_crc = reported->active_crc();
    flash.program = reported->program();
    canopen::NodeTelemetry telemetry;
    telemetry.tick_period_us = static_cast<std::uint16_t>(last_period_us > 65535 ? 65535 : last_period_us);
    telemetry.late_ticks = static_cast<std::uint16_t>(backend.late_ticks() > 65535 ? 65535 : backend.late_ticks());
    // The ZMP from the ankle F/T nodes (control::measured_zmp), pelvis frame, [0.1 mm].
    double zmp_odometry[2], zmp_pelvis[2];
    if (walk_owner && control::measured_zmp(g_walk_model, g_walk, sensors, zmp_odometry, zmp_pelvis)) {
      telemetry.zmp_x_decimm = static_cast<std::int16_t>(std::fmax(-32767.0, std::fmin(32767.0, std::round(zmp_pelvis[0] * 1e4))));
      telemetry.zmp_y_decimm = static_cast<std::int16_t>(std::fmax(-32767.0, std::fmin(32767.0, std::round(zmp_pelvis[1] * 1e4))));
    }
    CanFrame out[6];
    const int n_out = node.process(now_us, status, telemetry, flash, out, 6);
    for (int i = 0; i < n_out; ++i) {
      if (!node_bus.send(out[i])) ++node_tx_dropped;
      if (out[i].id == canopen::kFlashId && flashing) reported = reported == &slots ? &model_slots : &slots;
    }
    g_compute.add(monotonic_us() - wake);
    return true;
  };
  auto hooks = control::callable_hooks(before_wait, on_wake, control_tick, on_written);
  // Heap allocations of the whole process while the tick loop runs (hal/linux heap_counter:
  // malloc and operator new interposed): the firmware has none, and neither may the runtime
  // around it (frames, flashing, printing). Counted, printed, and judged by the vcan tests.
  linux_support::HeapCounter::begin();
  const control::TickLoopResult loop = control::run_ticks(backend, ticks, now_us, sensors, command, hooks);
  const std::uint64_t loop_allocations = linux_support::HeapCounter::end();
  // read errors are counted by the control hook (a drive fault is a stop, not an error)
  hal_errors += loop.wait_errors + loop.write_errors;
  const double elapsed_s = (monotonic_us() - started) * 1e-6;
  hs = backend.deactivate();
  if (hs != hal::HalStatus::ok)
    std::fprintf(stderr, "walkreach-controller: deactivate failed: %s: %s\n", hal::name(hs), backend.last_error());

  const control::ControllerTelemetry& t = controller.telemetry();
  if (walking_mode)
    std::printf("walk: state %s, %d steps, %u replans, %u goals refused\n", control::name(g_walk.state),
                g_walk.steps_completed, g_walk.replans, g_walk.refused);
  std::printf("state %s after %u ticks, HAL errors %u, late ticks (>1 ms) %u, missed deadlines %u\n",
              control::name(t.state), t.tick, hal_errors, backend.late_ticks(), backend.missed_deadlines());
  if (linux_support::HeapCounter::available())
    std::printf("heap allocations in the tick loop: %llu\n", static_cast<unsigned long long>(loop_allocations));
  else
    std::printf("heap allocations in the tick loop: not counted (sanitizer build)\n");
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
    for (int k = 0; k < hal::kSensorNodes; ++k)  // the sensor nodes on this bus (docs/can.md "Sensor nodes")
      if (g_config.sensor_node[k] != 0 && g_config.sensor_bus[k] == b)
        traffic.extra_bits_per_period += k == 2 ? canopen::kImuBitsPerPeriod : canopen::kWrenchBitsPerPeriod;
    std::printf("bus %s: %d drives, tx %llu rx %llu frames, tx dropped %llu, rx overflow %u, "
                "measured load %.1f %%, worst-case computed %.1f %%\n",
                g_config.bus_names[b], drives, static_cast<unsigned long long>(c.tx_frames),
                static_cast<unsigned long long>(c.rx_frames), static_cast<unsigned long long>(c.tx_dropped),
                c.rx_overflow, 100.0 * static_cast<double>(c.tx_bits + c.rx_bits) / (elapsed_s * 1e6),
                100.0 * canopen::worst_case_load(traffic));
  }
  for (int k = 0; k < hal::kSensorNodes; ++k) {
    static const char* const kNames[hal::kSensorNodes] = {"right ankle F/T", "left ankle F/T", "trunk IMU"};
    const hal::SensorDiagnostics& sd = backend.sensor(k);
    std::printf("sensor node %s: %u samples, %u frames, %u ticks without a fresh sample, %u malformed\n", kNames[k],
                sd.samples, sd.frames, sd.missing_ticks, sd.malformed);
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
