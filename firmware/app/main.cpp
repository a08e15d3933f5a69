// walkreach-controller: the firmware's Linux app. Runs the 5 ms tick loop of the controller
// against a HAL backend chosen at start-up and prints tick timing when it ends.
//
//   walkreach-controller [--hal mock] [--seconds S] [--lockstep]
//   walkreach-controller --hal socketcan [--buses IF0,IF1,IF2,IF3] [--node-bus IF]
//                        [--state-dir DIR] [--public-key HEX|FILE] [--model-hash HEX] [--walk] [--seconds S]
//                        [--rt-priority P] [--heartbeat-timeout-ms MS] [--sdo-timeout-ms MS]
//
// Thin by design (a thin app around the pure firmware libraries): argument parsing, backend
// selection, the loop, timing. Everything else is in the firmware libraries.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "firmware/app/can_runtime.hpp"
#include "firmware/app/slot_files.hpp"
#include "firmware/common/latency_histogram.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/tick_loop.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "hal/hal.hpp"
#include "hal/linux/arg_list.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/mock/mock_hal.hpp"

namespace {

using walkreach::LatencyHistogram;
using namespace walkreach;

double monotonic_us() { return static_cast<double>(linux_support::monotonic_us()); }

struct Options {
  const char* hal = "mock";
  double seconds = 3.0;
  bool lockstep = false;
};

int usage() {
  std::fprintf(stderr,
               "usage: walkreach-controller [--hal mock] [--seconds S] [--lockstep]\n"
               "       walkreach-controller --hal socketcan [--buses IF0,IF1,IF2,IF3] [--node-bus IF]\n"
               "                            [--state-dir DIR] [--public-key HEX|FILE] [--model-hash HEX] [--walk]\n"
               "                            [--seconds S]\n"
               "                            [--rt-priority P] [--heartbeat-timeout-ms MS] [--sdo-timeout-ms MS]\n");
  return 2;
}

LatencyHistogram g_compute;  // static: 160 KiB each, not on the stack
LatencyHistogram g_period;

}  // namespace

int main(int argc, char** argv) {
  Options options;
  app::CanRuntimeOptions can;
  static const linux_support::OptionSpec kOptions[] = {
      {"hal", true},        {"seconds", true},   {"lockstep", false},   {"buses", true},
      {"node-bus", true},   {"state-dir", true}, {"public-key", true},  {"model-hash", true},
      {"rt-priority", true}, {"heartbeat-timeout-ms", true}, {"sdo-timeout-ms", true}, {"walk", false},
  };
  linux_support::ArgList args(argc, argv, kOptions, static_cast<int>(sizeof kOptions / sizeof kOptions[0]));
  options.hal = args.value("hal", "mock");
  const bool socketcan = std::strcmp(options.hal, "socketcan") == 0;
  static const char* const kCanOnly[] = {"buses", "node-bus", "state-dir", "public-key", "model-hash", "rt-priority",
                                         "heartbeat-timeout-ms", "sdo-timeout-ms", "walk"};
  for (const char* o : kCanOnly) args.refuse_unless(o, socketcan, "applies to --hal socketcan only");
  args.refuse_unless("lockstep", !socketcan, "applies to --hal mock only");
  double seconds = options.seconds;
  long heartbeat_ms = static_cast<long>(can.heartbeat_timeout_ms), rt_priority = can.rt_priority;
  long sdo_ms = static_cast<long>(can.sdo_timeout_ms);
  unsigned long long model_hash = can.model_hash;
  args.number("seconds", seconds);
  args.integer("heartbeat-timeout-ms", heartbeat_ms);
  args.integer("sdo-timeout-ms", sdo_ms);
  args.integer("rt-priority", rt_priority);
  args.hex("model-hash", model_hash);
  if (!args.ok()) {
    std::fprintf(stderr, "walkreach-controller: %s\n", args.error());
    return usage();
  }
  if (!(seconds > 0.0) || seconds > 86400.0 || heartbeat_ms < 10 || heartbeat_ms > 60000 || sdo_ms < 10 ||
      sdo_ms > 60000)
    return usage();
  const bool seconds_given = args.has("seconds");
  options.seconds = seconds;
  options.lockstep = args.has("lockstep");
  can.buses = args.value("buses", can.buses);
  can.node_bus = args.value("node-bus", can.node_bus);
  can.state_dir = args.value("state-dir", can.state_dir);
  can.public_key = args.value("public-key", can.public_key);
  can.walk = args.has("walk");
  can.model_hash = model_hash;
  can.rt_priority = static_cast<int>(rt_priority);
  can.heartbeat_timeout_ms = static_cast<std::uint32_t>(heartbeat_ms);
  can.sdo_timeout_ms = static_cast<std::uint32_t>(sdo_ms);
  if (can.public_key != nullptr) {
    // Checked before any backend starts, whichever it is: a small-order, non-canonical or
    // off-curve key is refused with the reason (docs/can.md "Signature").
    std::uint8_t key[32];
    if (!app::load_public_key_or_report(can.public_key, key)) return 2;
  }
  if (std::strcmp(options.hal, "socketcan") == 0) {
    can.seconds = seconds_given ? options.seconds : 0.0;  // socketcan: runs until SIGTERM by default
    return app::run_can(can);
  }
  if (std::strcmp(options.hal, "mock") != 0) {
    std::fprintf(stderr, "walkreach-controller: unknown HAL backend '%s' (available: mock, socketcan)\n", options.hal);
    return 2;
  }

  static hal::MockConfig mock_config;  // static: fixed storage, no heap
  mock_config.joint_count = model::kHrp2JointCount;
  mock_config.real_time = !options.lockstep;
  for (int i = 0; i < model::kHrp2JointCount; ++i) mock_config.velocity_limit[i] = 3.0;
  static hal::MockHal mock(mock_config);
  hal::HardwareInterface& backend = mock;

  static control::ControllerConfig config;
  config.joint_count = backend.joint_count();
  for (int i = 0; i < config.joint_count; ++i) config.velocity_limit[i] = 1.0;  // [rad/s] conservative
  static control::Controller controller;
  if (controller.configure(config) != Status::ok) return 1;

  hal::HalStatus hs = backend.configure();
  if (hs != hal::HalStatus::ok) {
    std::fprintf(stderr, "walkreach-controller: configure failed: %s\n", hal::name(hs));
    return 1;
  }
  static hal::SensorFrame sensors;
  static hal::JointCommand command;
  std::uint64_t now_us = 0;
  hs = control::first_tick(backend, capacity::kControlPeriodUs, now_us, sensors);
  if (hs != hal::HalStatus::ok) {
    std::fprintf(stderr, "walkreach-controller: could not read the sensors: %s\n", hal::name(hs));
    return 1;
  }
  if (backend.activate() != hal::HalStatus::ok || controller.start(sensors) != Status::ok) {
    std::fprintf(stderr, "walkreach-controller: could not activate\n");
    return 1;
  }
  // Scripted posture change: from the drives' start posture to half-sitting.
  const Status posture = controller.request_posture(model::kHrp2HalfSitting, 2.0);
  if (posture != Status::ok) {
    std::fprintf(stderr, "walkreach-controller: half-sitting refused: %s\n", name(posture));
    return 1;
  }

  const auto ticks = static_cast<std::uint32_t>(options.seconds * 1e6 / capacity::kControlPeriodUs);
  std::printf("walkreach-controller: backend %s, %s, %u ticks of %u us\n", backend.backend_name(),
              options.lockstep ? "lockstep" : "real time", ticks, capacity::kControlPeriodUs);
  // The tick loop (firmware/control/tick_loop.hpp): goals from the backend's queue, the
  // controller's tick, the wake-up period and the compute time of each tick.
  struct MockTicks : control::TickHooks {
    hal::HardwareInterface* backend = nullptr;
    control::Controller* controller = nullptr;
    double last_wake = 0.0, wake = 0.0;
    bool on_wake(const control::TickTime& t, hal::HalStatus) {
      wake = monotonic_us();
      if (t.index > 0) g_period.add(wake - last_wake);
      last_wake = wake;
      return true;
    }
    bool control(const control::TickTime& t, hal::HalStatus, const hal::SensorFrame& s, hal::JointCommand& c) {
      hal::Goal goal;
      // A refused goal is counted in telemetry().rejected_goals (last_verdict says why).
      while (backend->poll_goal(goal)) static_cast<void>(controller->submit_goal(goal));
      // The tick always writes a finite command (the held posture on bad sensors); a sensor
      // fault is counted in telemetry().sensor_faults.
      static_cast<void>(controller->tick(s, t.now_us, t.dt_us, c));
      return true;
    }
    bool on_written(const control::TickTime&, hal::HalStatus) {
      g_compute.add(monotonic_us() - wake);
      return true;
    }
  } hooks;
  hooks.backend = &backend;
  hooks.controller = &controller;
  hooks.last_wake = monotonic_us();
  const control::TickLoopResult loop = control::run_ticks(backend, ticks, now_us, sensors, command, hooks);
  // late ticks are counted by the backend (late_ticks below); any other failed call is an error
  std::uint32_t hal_errors = loop.wait_errors + loop.read_errors + loop.write_errors;
  if (backend.deactivate() != hal::HalStatus::ok) ++hal_errors;

  const control::ControllerTelemetry& t = controller.telemetry();
  std::printf("state %s after %u ticks, HAL errors %u, late ticks %u\n", control::name(t.state), t.tick, hal_errors,
              mock.late_ticks());
  std::printf("tick compute [us]: median %.0f  p99 %.0f  max %.1f  mean %.2f\n", g_compute.percentile(0.5),
              g_compute.percentile(0.99), g_compute.max(), g_compute.mean());
  if (!options.lockstep)
    std::printf("tick period  [us]: median %.0f  p99 %.0f  max %.1f  (target %u)\n", g_period.percentile(0.5),
                g_period.percentile(0.99), g_period.max(), capacity::kControlPeriodUs);
  double worst = 0.0;
  for (int i = 0; i < config.joint_count; ++i) {
    const double e = sensors.q[i] - model::kHrp2HalfSitting[i];
    if (e * e > worst) worst = e * e;
  }
  std::printf("largest joint error to half-sitting: %.4f rad\n", worst > 0 ? __builtin_sqrt(worst) : 0.0);
  return hal_errors == 0 ? 0 : 1;
}
