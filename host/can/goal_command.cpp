// walkreach goal: sends one GOAL frame to the controller node and reports its verdict from
// the STATUS / REJECT frames (docs/can.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "host/can/can_tools.hpp"
#include "host/cli/command.hpp"

using namespace walkreach;

namespace {

struct GoalOptions {
  std::string bus;
  hal::Goal goal;
  double timeout_s = 1.0;
  int sequence = -1;  // -1: the next after the controller's active goal
};

int send_goal(const GoalOptions& o) {
  hal::Goal goal = o.goal;
  const double timeout = o.timeout_s;
  canopen::CanFrame frame;
  if (canopen::encode_goal(goal, frame) != canopen::FrameStatus::ok)
    throw cli::UsageError{"goal does not fit the GOAL frame (each value within +-32.767 m)"};
  host::HostBus bus(o.bus);
  if (o.sequence >= 0) {
    goal.sequence = static_cast<std::uint16_t>(o.sequence);
  } else {
    // The next sequence after the active goal's (from a STATUS frame), so it is not stale.
    canopen::CanFrame f;
    canopen::NodeStatus st;
    const double until = host::now_s() + 0.5;
    goal.sequence = 1;
    while (bus.receive_until(f, until))
      if (canopen::decode_status(f, st) == canopen::FrameStatus::ok) {
        goal.sequence = static_cast<std::uint16_t>(st.goal_sequence + 1);
        break;
      }
  }
  // Only the sequence changed since the encode_goal above accepted the values.
  static_cast<void>(canopen::encode_goal(goal, frame));
  bus.send(frame);
  const double until = host::now_s() + timeout;
  canopen::CanFrame f;
  while (bus.receive_until(f, until)) {
    canopen::NodeStatus st;
    canopen::RejectReport rej;
    if (canopen::decode_status(f, st) == canopen::FrameStatus::ok && (st.flags & canopen::kFlagHasGoal) &&
        st.goal_sequence == goal.sequence) {
      std::printf("goal %u accepted: distance %.3f m, lateral %.3f m, depth %.3f m\n", goal.sequence,
                  goal.drawer_distance_m, goal.lateral_offset_m, goal.object_depth_m);
      return 0;
    }
    if (canopen::decode_reject(f, rej) == canopen::FrameStatus::ok && rej.can_id == canopen::kGoalId &&
        rej.sequence == goal.sequence) {
      std::printf("goal %u rejected: %s\n", goal.sequence, canopen::name(rej.reason));
      return 1;
    }
  }
  std::fprintf(stderr, "walkreach goal: no answer from the controller on %s within %.1f s\n", o.bus.c_str(),
               timeout);
  return 1;
}

}  // namespace

WALKREACH_COMMAND(can_goal, "goal", "send a goal (metres, relative to the pelvis) to the controller") {
  auto o = std::make_shared<GoalOptions>();
  app.add_option("--bus", o->bus, "CAN interface, e.g. vcan0")->required();
  cli::add_number(app, "--distance", o->goal.drawer_distance_m, "distance to the drawer [m]")->required();
  cli::add_number(app, "--depth", o->goal.object_depth_m, "depth of the object in the drawer [m]")->required();
  cli::add_number(app, "--lateral", o->goal.lateral_offset_m, "lateral offset of the drawer, +y left [m]");
  app.add_option("--sequence", o->sequence, "goal sequence number (default: the next after the active goal's)")
      ->check(CLI::Range(0, 65535));
  cli::add_number(app, "--timeout", o->timeout_s, "wait this long for the verdict [s]")->check(CLI::Range(1e-3, 3600.0));
  return [o] { return send_goal(*o); };
}
