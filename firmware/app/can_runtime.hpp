// The controller app over SocketCAN: drive buses through hal/socketcan, the controller's
// own node on the node bus (goals, commands, status, telemetry, table flashing).
#pragma once

#include <cstdint>

namespace walkreach::app {

struct CanRuntimeOptions {
  const char* buses = "vcan0,vcan1,vcan2,vcan3";  // drive buses, comma separated
  const char* node_bus = "vcan4";                 // the controller node's bus
  const char* state_dir = nullptr;                // A/B table slots; nullptr: no flashing
  const char* public_key = nullptr;               // hex Ed25519 public key or a file holding it
  // Tables must be made for this model; 0: for the active model table's (a model table is
  // then taken whatever its hash).
  std::uint64_t model_hash = 0;
  // --walk: goals run the walking controller on the active model table (program 2) and
  // primitive table (program 1) of the A/B slots (docs/can.md "The walk over CAN").
  bool walk = false;
  double seconds = 0.0;                           // 0: until SIGINT/SIGTERM
  int rt_priority = 0;                            // SCHED_FIFO priority of the tick loop; 0: normal
  std::uint32_t heartbeat_timeout_ms = 400;       // drive heartbeat consumer time (4 producer periods)
  std::uint32_t sdo_timeout_ms = 1000;            // SDO server: a transfer idle this long is aborted
};

int run_can(const CanRuntimeOptions& options);

}  // namespace walkreach::app
