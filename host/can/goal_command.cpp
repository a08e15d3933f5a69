// walkreach goal: sends one GOAL frame to the controller node and reports its verdict from
// the STATUS / REJECT frames (docs/can.md).
#include <cmath>
#include <cstdio>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "host/can/can_tools.hpp"
#include "host/cli/command.hpp"

using namespace walkreach;

WALKREACH_COMMAND(can_goal, "goal",
                  "--bus IF --distance D --depth d [--lateral y] [--sequence N]  send a goal (metres) to the controller") {
  cli::Options o(args);
  o.only({"bus", "distance", "depth", "lateral", "sequence", "timeout"});
  hal::Goal goal;
  goal.drawer_distance_m = o.number("distance");
  goal.object_depth_m = o.number("depth");
  goal.lateral_offset_m = o.number("lateral", 0.0);
  const double timeout = o.number("timeout", 1.0);
  canopen::CanFrame frame;
  if (canopen::encode_goal(goal, frame) != canopen::FrameStatus::ok)
    throw cli::UsageError{"goal does not fit the GOAL frame (each value within +-32.767 m)"};
  host::HostBus bus(o.get("bus"));
  if (o.has("sequence")) {
    const double s = o.number("sequence");
    if (s < 0 || s > 65535 || s != std::floor(s)) throw cli::UsageError{"--sequence must be an integer 0..65535"};
    goal.sequence = static_cast<std::uint16_t>(s);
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
  canopen::encode_goal(goal, frame);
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
  std::fprintf(stderr, "walkreach goal: no answer from the controller on %s within %.1f s\n", o.get("bus").c_str(),
               timeout);
  return 1;
}
