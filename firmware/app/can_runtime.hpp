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
  std::uint64_t model_hash = 0;                   // tables must be made for this model
  // The model table (walkreach model build): with it, goals run the walking controller on
  // the primitive table of the active slot (docs/can.md "The walk over CAN"); the model
  // hash is then the table's own (--model-hash, if given, must equal it).
  const char* model_table = nullptr;
  double seconds = 0.0;                           // 0: until SIGINT/SIGTERM
  int rt_priority = 0;                            // SCHED_FIFO priority of the tick loop; 0: normal
  std::uint32_t heartbeat_timeout_ms = 400;       // drive heartbeat consumer time (4 producer periods)
  std::uint32_t sdo_timeout_ms = 1000;            // SDO server: a transfer idle this long is aborted
};

int run_can(const CanRuntimeOptions& options);

}  // namespace walkreach::app
