// The controller as a CAN node (node id 0x10 on the node bus): decodes what the host
// sends (GOAL, COMMAND, SDO requests), rejects everything else with a REJECT frame, and
// schedules what the controller reports (STATUS 10 Hz + on events, TELEMETRY 50 Hz, FLASH
// 1 Hz + on events, heartbeat 0x710 every 100 ms). Pure: frames in, frames out, time passed
// in, like CANopenNode's CO_process().
//
// Goals are rate limited (token bucket) so that a flood cannot make the planner replan at
// the frame rate; rejects are reported at most once per process() call (one per tick),
// the REJECT frame's total counts all of them.
#pragma once

#include <cstdint>

#include "firmware/canopen/can_frame.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "hal/types.hpp"

namespace walkreach::canopen {

struct NodeAction {
  enum class Kind : std::uint8_t { none = 0, goal = 1, command = 2, sdo = 3, nmt = 4 };
  Kind kind = Kind::none;
  hal::Goal goal{};
  NodeCommand command = NodeCommand::stop;
  std::uint8_t argument = 0;
};

struct ControllerNodeConfig {
  double goal_rate_per_s = 20.0;     // sustained goals per second the planner takes
  double goal_burst = 10.0;          // goals accepted back to back
  std::uint32_t status_period_us = 100000;
  std::uint32_t telemetry_period_us = 20000;
  std::uint32_t flash_period_us = 1000000;
  std::uint32_t heartbeat_period_us = 100000;
};

class ControllerNode {
 public:
  void configure(const ControllerNodeConfig& config, std::uint64_t now_us);

  // One frame from the node bus. A goal or command comes back as an action for the app
  // (which reports the verdict with report_verdict()); an SDO request as Kind::sdo (the app
  // hands it to the SDO server); anything else is rejected here.
  NodeAction on_frame(const CanFrame& frame, std::uint64_t now_us);

  // The verdict on the goal/command of the last action (accepted or a reject reason).
  void report_verdict(RejectReason reason, const CanFrame& frame, std::uint16_t sequence);
  void reject(RejectReason reason, const CanFrame& frame, std::uint16_t sequence = 0xFFFF);
  // Forces a STATUS (and FLASH) frame at the next process().
  void status_event() { status_due_ = true; }
  void flash_event() { flash_due_ = true; }

  // Frames due now, written to out (up to max). Call once per tick.
  int process(std::uint64_t now_us, const NodeStatus& status, const NodeTelemetry& telemetry,
              const FlashReport& flash, CanFrame* out, int max);

  std::uint32_t rejects() const { return reject_total_; }
  std::uint32_t goals_accepted() const { return goals_accepted_; }
  std::uint32_t frames_received() const { return frames_received_; }
  RejectReport last_reject() const { return last_reject_; }

 private:
  ControllerNodeConfig config_{};
  double tokens_ = 0.0;
  std::uint64_t tokens_at_us_ = 0;
  std::uint64_t next_status_us_ = 0, next_telemetry_us_ = 0, next_flash_us_ = 0, next_heartbeat_us_ = 0;
  bool status_due_ = true;
  bool flash_due_ = true;
  bool reject_due_ = false;
  RejectReport last_reject_{};
  std::uint32_t reject_total_ = 0;
  std::uint32_t goals_accepted_ = 0;
  std::uint32_t frames_received_ = 0;
  std::uint8_t status_counter_ = 0;
};

}  // namespace walkreach::canopen
