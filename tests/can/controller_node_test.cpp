// The controller node's frame handling: documented goals become actions, everything else
// is rejected with the documented reason; a flood is rate limited (token bucket: burst 10,
// 20 per second) and answered by at most one REJECT per tick; STATUS at 10 Hz plus events,
// heartbeat every 100 ms. Also the exact frame length against a hand-stuffed frame.
#include <gtest/gtest.h>

#include <random>

#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/controller_node.hpp"

namespace walkreach::canopen {
namespace {

CanFrame goal_frame(std::uint16_t seq, double distance = 2.0) {
  hal::Goal g{distance, 0.0, 0.2, seq};
  CanFrame f;
  EXPECT_EQ(encode_goal(g, f), FrameStatus::ok);
  return f;
}

int count_id(const CanFrame* out, int n, std::uint32_t id) {
  int k = 0;
  for (int i = 0; i < n; ++i) k += out[i].id == id;
  return k;
}

TEST(ControllerNode, goal_becomes_an_action_and_bad_frames_are_rejected_with_reasons) {
  ControllerNode node;
  node.configure({}, 0);
  NodeAction a = node.on_frame(goal_frame(3), 0);
  ASSERT_EQ(a.kind, NodeAction::Kind::goal);
  EXPECT_EQ(a.goal.sequence, 3);
  EXPECT_DOUBLE_EQ(a.goal.drawer_distance_m, 2.0);

  CanFrame out[8];
  struct Case {
    CanFrame frame;
    RejectReason reason;
  };
  CanFrame short_goal = goal_frame(4);
  short_goal.dlc = 5;
  CanFrame unknown;
  unknown.id = 0x123;
  unknown.dlc = 1;
  CanFrame bad_command = encode_command(NodeCommand::posture, 0);
  bad_command.data[0] = 77;
  CanFrame remote = goal_frame(5);
  remote.remote = true;
  CanFrame short_sdo;
  short_sdo.id = kControllerSdoRx;
  short_sdo.dlc = 4;
  for (const Case& c : {Case{short_goal, RejectReason::wrong_dlc}, Case{unknown, RejectReason::unknown_id},
                        Case{bad_command, RejectReason::unknown_command}, Case{remote, RejectReason::not_data},
                        Case{short_sdo, RejectReason::wrong_dlc}}) {
    EXPECT_EQ(node.on_frame(c.frame, 0).kind, NodeAction::Kind::none);
    const int n = node.process(0, {}, {}, {}, out, 8);
    ASSERT_EQ(count_id(out, n, kRejectId), 1);
    for (int i = 0; i < n; ++i)
      if (out[i].id == kRejectId) {
        RejectReport r;
        ASSERT_EQ(decode_reject(out[i], r), FrameStatus::ok);
        EXPECT_EQ(r.reason, c.reason);
        EXPECT_EQ(r.can_id, c.frame.id & 0x7FF);
      }
  }
  // The app reports the goal check's verdict for a decoded goal.
  node.report_verdict(RejectReason::distance_out_of_range, goal_frame(9, 20.0), 9);
  const int n = node.process(0, {}, {}, {}, out, 8);
  ASSERT_EQ(count_id(out, n, kRejectId), 1);
}

TEST(ControllerNode, flood_is_rate_limited_and_answered_once_per_tick) {
  ControllerNode node;
  node.configure({}, 0);
  int accepted = 0;
  std::uint64_t t = 0;
  int reject_frames = 0;
  CanFrame out[8];
  // 10,000 goals/s for 2 s: 50 per 5 ms tick.
  for (int tick = 0; tick < 400; ++tick, t += 5000) {
    for (int k = 0; k < 50; ++k)
      accepted += node.on_frame(goal_frame(static_cast<std::uint16_t>(tick * 50 + k)), t).kind == NodeAction::Kind::goal;
    reject_frames += count_id(out, node.process(t, {}, {}, {}, out, 8), kRejectId);
  }
  // burst 10 + 20/s over ~2 s
  EXPECT_GE(accepted, 10 + 38);
  EXPECT_LE(accepted, 10 + 41);
  EXPECT_EQ(reject_frames, 400);  // one per tick, not one per frame
  EXPECT_EQ(node.rejects(), 20000u - static_cast<unsigned>(accepted));
  EXPECT_EQ(node.last_reject().reason, RejectReason::rate_limited);
}

TEST(ControllerNode, status_at_10_hz_heartbeat_at_10_hz_telemetry_at_50_hz) {
  ControllerNode node;
  node.configure({}, 0);
  int status = 0, heartbeat = 0, telemetry = 0, flash = 0;
  CanFrame out[8];
  for (std::uint64_t t = 0; t < 1000000; t += 5000) {
    const int n = node.process(t, {}, {}, {}, out, 8);
    status += count_id(out, n, kStatusId);
    heartbeat += count_id(out, n, kControllerHeartbeat);
    telemetry += count_id(out, n, kTelemetryId);
    flash += count_id(out, n, kFlashId);
  }
  EXPECT_EQ(status, 10);
  EXPECT_EQ(heartbeat, 10);
  EXPECT_EQ(telemetry, 50);
  EXPECT_EQ(flash, 1);
  node.status_event();
  EXPECT_EQ(count_id(out, node.process(1000000, {}, {}, {}, out, 8), kStatusId), 1);  // event: at once
}

TEST(BusLoad, exact_length_of_an_all_zero_frame_counted_by_hand) {
  // SOF, id 0x000, RTR, IDE, r0, DLC 0 and CRC 0: 34 dominant bits in a row; a stuff bit after
  // every 5 -> 6 stuff bits; + 13 fixed bits = 53.
  CanFrame f;
  f.id = 0;
  f.dlc = 0;
  EXPECT_EQ(exact_frame_bits(f), 53u);
}

TEST(BusLoad, exact_length_lies_between_the_unstuffed_and_the_worst_case_length) {
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    CanFrame f;
    f.id = rng() & 0x7FF;
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    const std::uint32_t bits = exact_frame_bits(f);
    EXPECT_GE(bits, 47u + 8u * f.dlc);
    EXPECT_LE(bits, worst_case_frame_bits(f.dlc));
  }
}

}  // namespace
}  // namespace walkreach::canopen
