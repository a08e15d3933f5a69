// Codecs of the drive and controller-node frames, NMT/heartbeat/EMCY, and the bus-load
// formula. References: CiA 301 byte layouts, the worst-case frame lengths of Davis et al.
// 2007 (0 bytes: 55 bits, 8 bytes: 135 bits), hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/sensor_pdo.hpp"

namespace walkreach::canopen {
namespace {

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

TEST(BusLoad, worst_case_frame_lengths_match_the_literature) {
  EXPECT_EQ(worst_case_frame_bits(0), 55u);
  EXPECT_EQ(worst_case_frame_bits(1), 65u);
  EXPECT_EQ(worst_case_frame_bits(6), 115u);
  EXPECT_EQ(worst_case_frame_bits(8), 135u);
}

TEST(BusLoad, eight_drives_per_bus_stay_under_sixty_percent_and_thirty_on_one_bus_do_not) {
  BusTraffic legs;  // RLEG + CHEST, or LLEG + HEAD
  legs.drives = 8;
  // 55 + 8 * (115 + 135) + 8 * 65 * 0.05 = 2081 bits in 5000 bits
  EXPECT_NEAR(worst_case_load(legs), 2081.0 / 5000.0, 1e-12);
  EXPECT_LT(worst_case_load(legs), 0.60);
  BusTraffic arm;
  arm.drives = 7;
  EXPECT_NEAR(worst_case_load(arm), (55.0 + 7 * 250.0 + 7 * 3.25) / 5000.0, 1e-12);
  BusTraffic all;
  all.drives = 30;
  EXPECT_GT(worst_case_load(all), 1.0);
  BusTraffic twelve;
  twelve.drives = 12;  // both legs on one bus: over the limit
  EXPECT_GT(worst_case_load(twelve), 0.60);
}

TEST(Nmt, start_all_nodes_is_01_00_on_id_0) {
  const CanFrame f = encode_nmt(NmtCommand::start, 0);
  EXPECT_EQ(f.id, 0u);
  EXPECT_EQ(f.dlc, 2);
  EXPECT_EQ(f.data[0], 0x01);
  EXPECT_EQ(f.data[1], 0x00);
  NmtCommand c;
  std::uint8_t node;
  EXPECT_EQ(decode_nmt(frame(0, {0x81, 5}), c, node), FrameStatus::ok);
  EXPECT_EQ(c, NmtCommand::reset_node);
  EXPECT_EQ(node, 5);
  EXPECT_EQ(decode_nmt(frame(0, {0x03, 5}), c, node), FrameStatus::bad_value);
  EXPECT_EQ(decode_nmt(frame(0, {0x01}), c, node), FrameStatus::wrong_dlc);
}

TEST(Heartbeat, decodes_states_and_rejects_others) {
  std::uint8_t node;
  NmtState s;
  EXPECT_EQ(decode_heartbeat(frame(0x705, {0x05}), node, s), FrameStatus::ok);
  EXPECT_EQ(node, 5);
  EXPECT_EQ(s, NmtState::operational);
  EXPECT_EQ(decode_heartbeat(frame(0x705, {0x06}), node, s), FrameStatus::bad_value);
  EXPECT_EQ(decode_heartbeat(frame(0x705, {0x05, 0}), node, s), FrameStatus::wrong_dlc);
  EXPECT_EQ(decode_heartbeat(frame(0x700, {0x05}), node, s), FrameStatus::wrong_id);
  const CanFrame hb = encode_heartbeat(0x10, NmtState::pre_operational);
  EXPECT_EQ(hb.id, 0x710u);
  EXPECT_EQ(hb.data[0], 0x7F);
}

TEST(HeartbeatConsumer, silent_node_is_lost_once_after_the_consumer_time) {
  HeartbeatConsumer c;
  const std::uint8_t nodes[] = {1, 2, 3};
  ASSERT_TRUE(c.configure(nodes, 3, 300000));
  EXPECT_EQ(c.process(10'000'000).kind, HeartbeatEventKind::none);  // not monitored before first heartbeat
  for (std::uint8_t n : nodes) c.on_heartbeat(n, NmtState::operational, 0);
  EXPECT_TRUE(c.all_in(NmtState::operational));
  c.on_heartbeat(1, NmtState::operational, 250000);
  c.on_heartbeat(3, NmtState::operational, 250000);
  EXPECT_EQ(c.process(300000).kind, HeartbeatEventKind::none);  // exactly the consumer time: tolerated
  const HeartbeatEvent e = c.process(300001);
  EXPECT_EQ(e.kind, HeartbeatEventKind::lost);
  EXPECT_EQ(e.node_id, 2);
  EXPECT_EQ(c.process(300002).kind, HeartbeatEventKind::none);  // reported once
  EXPECT_FALSE(c.heard(2));
  EXPECT_EQ(c.on_heartbeat(2, NmtState::boot_up, 400000).kind, HeartbeatEventKind::rebooted);
  EXPECT_EQ(c.on_heartbeat(1, NmtState::pre_operational, 400000).kind, HeartbeatEventKind::left_operational);
}

TEST(HeartbeatConsumer, shutdown_waits_for_every_node_still_heard_and_skips_lost_ones) {
  HeartbeatConsumer c;
  const std::uint8_t nodes[] = {1, 2, 3};
  ASSERT_TRUE(c.configure(nodes, 3, 300000));
  EXPECT_TRUE(c.all_alive_in(NmtState::stopped));  // nobody heard yet: nothing to wait for
  for (std::uint8_t n : nodes) c.on_heartbeat(n, NmtState::operational, 0);
  c.on_heartbeat(1, NmtState::stopped, 200000);
  c.on_heartbeat(2, NmtState::stopped, 200000);
  EXPECT_FALSE(c.all_alive_in(NmtState::stopped));  // node 3 still operational
  EXPECT_FALSE(c.all_in(NmtState::stopped));
  EXPECT_EQ(c.process(300001).node_id, 3);           // node 3 goes silent: lost
  EXPECT_TRUE(c.all_alive_in(NmtState::stopped));   // a lost node is not waited for
  EXPECT_FALSE(c.all_in(NmtState::stopped));
  c.on_heartbeat(3, NmtState::pre_operational, 400000);  // heard again, not stopped
  EXPECT_FALSE(c.all_alive_in(NmtState::stopped));
}

TEST(CobId, is_function_takes_node_ids_1_to_127_of_its_base_only) {
  EXPECT_TRUE(is_function(0x181, kTpdo1Base));
  EXPECT_TRUE(is_function(0x1FF, kTpdo1Base));
  EXPECT_FALSE(is_function(0x180, kTpdo1Base));  // node 0 is not a node
  EXPECT_FALSE(is_function(0x200, kTpdo1Base));
  EXPECT_TRUE(is_function(0x201, kRpdo1Base));
  EXPECT_FALSE(is_function(0x181, kRpdo1Base));
}

TEST(Emcy, decodes_code_register_and_manufacturer_bytes) {
  Emergency e;
  ASSERT_EQ(decode_emcy(frame(0x083, {0x11, 0x86, 0x80, 1, 2, 3, 4, 5}), e), FrameStatus::ok);
  EXPECT_EQ(e.node_id, 3);
  EXPECT_EQ(e.error_code, 0x8611);
  EXPECT_EQ(e.error_register, 0x80);
  EXPECT_EQ(e.manufacturer[4], 5);
  EXPECT_STREQ(describe_emcy(0x8611), "following error (position)");
  EXPECT_STREQ(describe_emcy(0x4210), "temperature");
  EXPECT_EQ(decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), e), FrameStatus::wrong_id);  // SYNC id
  EXPECT_EQ(decode_emcy(frame(0x083, {0x11, 0x86}), e), FrameStatus::wrong_dlc);
  const CanFrame back = encode_emcy(e);
  EXPECT_EQ(back.id, 0x083u);
  EXPECT_EQ(back.data[0], 0x11);
  EXPECT_EQ(back.data[1], 0x86);
}

TEST(DrivePdo, rpdo_and_tpdo_have_the_documented_little_endian_layout) {
  DriveCommand c;
  c.x6040_controlword = 0x000F;
  c.x607a_target_position = -2;  // 0xFFFFFFFE
  const CanFrame r = encode_rpdo1(7, c);
  EXPECT_EQ(r.id, 0x207u);
  ASSERT_EQ(r.dlc, 6);
  const std::uint8_t expected[6] = {0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.data[i], expected[i]) << i;

  const CanFrame t = frame(0x187, {0x27, 0x12, 0x40, 0x42, 0x0F, 0x00, 0x9C, 0xFF});
  std::uint8_t node;
  DriveFeedback fb;
  ASSERT_EQ(decode_tpdo1(t, node, fb), FrameStatus::ok);
  EXPECT_EQ(node, 7);
  EXPECT_EQ(fb.x6041_statusword, 0x1227);
  EXPECT_EQ(fb.x6064_position_actual, 1000000);  // 0x000F4240 = 1 rad
  EXPECT_EQ(fb.x6077_torque_actual, -100);
  EXPECT_DOUBLE_EQ(counts_to_radians(fb.x6064_position_actual), 1.0);
  EXPECT_EQ(decode_tpdo1(frame(0x187, {1, 2, 3}), node, fb), FrameStatus::wrong_dlc);
  CanFrame remote = t;
  remote.remote = true;
  EXPECT_EQ(decode_tpdo1(remote, node, fb), FrameStatus::not_data);
}

TEST(DrivePdo, radians_to_counts_rounds_saturates_and_refuses_nan) {
  std::int32_t c = 0;
  EXPECT_EQ(radians_to_counts(-0.4538, c), FrameStatus::ok);
  EXPECT_EQ(c, -453800);
  EXPECT_EQ(radians_to_counts(1e9, c), FrameStatus::ok);
  EXPECT_EQ(c, 2147483647);
  EXPECT_EQ(radians_to_counts(std::numeric_limits<double>::quiet_NaN(), c), FrameStatus::bad_value);
}

TEST(GoalFrame, decodes_millimetres_and_not_a_number) {
  hal::Goal g;
  // distance 2.5 m = 2500 = 0x09C4, lateral -0.1 m = 0xFF9C, depth 0.2 m = 0x00C8, seq 7
  ASSERT_EQ(decode_goal(frame(0x210, {0xC4, 0x09, 0x9C, 0xFF, 0xC8, 0x00, 0x07, 0x00}), g), FrameStatus::ok);
  EXPECT_DOUBLE_EQ(g.drawer_distance_m, 2.5);
  EXPECT_DOUBLE_EQ(g.lateral_offset_m, -0.1);
  EXPECT_DOUBLE_EQ(g.object_depth_m, 0.2);
  EXPECT_EQ(g.sequence, 7);
  ASSERT_EQ(decode_goal(frame(0x210, {0x00, 0x80, 0, 0, 0, 0, 1, 0}), g), FrameStatus::ok);
  EXPECT_TRUE(std::isnan(g.drawer_distance_m));
  EXPECT_EQ(decode_goal(frame(0x210, {0xC4, 0x09}), g), FrameStatus::wrong_dlc);
  CanFrame out;
  hal::Goal nan_goal;
  nan_goal.drawer_distance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_goal(nan_goal, out), FrameStatus::bad_value);
  hal::Goal far;
  far.drawer_distance_m = 40.0;
  EXPECT_EQ(encode_goal(far, out), FrameStatus::bad_value);
  hal::Goal ok{2.5, -0.1, 0.2, 7};
  ASSERT_EQ(encode_goal(ok, out), FrameStatus::ok);
  EXPECT_EQ(out.data[0], 0xC4);
  EXPECT_EQ(out.data[3], 0xFF);
}

TEST(NodeFrames, status_reject_telemetry_flash_round_trip) {
  NodeStatus s{2, RobotFault::heartbeat_lost, 13, 4, 0x1234, kFlagHasGoal | kFlagSlotB, 99};
  NodeStatus s2;
  ASSERT_EQ(decode_status(encode_status(s), s2), FrameStatus::ok);
  EXPECT_EQ(s2.fault, RobotFault::heartbeat_lost);
  EXPECT_EQ(s2.fault_node, 13);
  EXPECT_EQ(s2.goal_sequence, 0x1234);
  EXPECT_EQ(s2.flags, kFlagHasGoal | kFlagSlotB);
  EXPECT_EQ(s2.counter, 99);
  RejectReport r{RejectReason::rate_limited, 8, 0x210, 77, 5000};
  RejectReport r2;
  ASSERT_EQ(decode_reject(encode_reject(r), r2), FrameStatus::ok);
  EXPECT_EQ(r2.reason, RejectReason::rate_limited);
  EXPECT_EQ(r2.can_id, 0x210);
  EXPECT_EQ(r2.total, 5000);
  NodeTelemetry t{-15, 300, 5012, 3};
  NodeTelemetry t2;
  ASSERT_EQ(decode_telemetry(encode_telemetry(t), t2), FrameStatus::ok);
  EXPECT_EQ(t2.zmp_x_decimm, -15);
  EXPECT_EQ(t2.tick_period_us, 5012);
  FlashReport f{5, 0, 1, 3, 0xDEADBEEF};
  FlashReport f2;
  ASSERT_EQ(decode_flash(encode_flash(f), f2), FrameStatus::ok);
  EXPECT_EQ(f2.active_crc, 0xDEADBEEFu);
  EXPECT_EQ(f2.active_slot, 1);
  EXPECT_EQ(f2.program, 1);
  // the model table's program, with no active slot (0xF on the bus, 0xFF decoded)
  FlashReport m{9, 0, 0xFF, 0, 0, 2};
  const CanFrame mf = encode_flash(m);
  EXPECT_EQ(mf.data[2], 0x2F);
  ASSERT_EQ(decode_flash(mf, f2), FrameStatus::ok);
  EXPECT_EQ(f2.program, 2);
  EXPECT_EQ(f2.active_slot, 0xFF);
  EXPECT_EQ(f2.status, 9);
  // a slot nibble other than A, B or none is no FLASH frame of ours
  CanFrame bad = mf;
  bad.data[2] = 0x12;
  EXPECT_EQ(decode_flash(bad, f2), FrameStatus::bad_value);
}

TEST(CommandFrame, posture_stop_resume_and_bad_values) {
  NodeCommand c;
  std::uint8_t arg;
  EXPECT_EQ(decode_command(frame(0x310, {1, 1}), c, arg), FrameStatus::ok);
  EXPECT_EQ(c, NodeCommand::posture);
  EXPECT_EQ(arg, 1);
  EXPECT_EQ(decode_command(frame(0x310, {9, 0}), c, arg), FrameStatus::bad_value);
  EXPECT_EQ(decode_command(frame(0x310, {1}), c, arg), FrameStatus::wrong_dlc);
  EXPECT_EQ(decode_command(frame(0x311, {1, 1}), c, arg), FrameStatus::wrong_id);
}

// ---- sensor nodes (docs/can.md "Sensor nodes") --------------------------------------------

TEST(SensorFrames, bus_load_with_the_sensor_nodes_matches_docs) {
  // docs/can.md "Load per bus": bus 0 (8 drives + right F/T + IMU), bus 1 (8 drives + left F/T)
  EXPECT_EQ(kWrenchBitsPerPeriod, 135u + 95u);
  EXPECT_EQ(kImuBitsPerPeriod, 135u + 2u * 115u);
  BusTraffic bus0, bus1;
  bus0.drives = bus1.drives = 8;
  bus0.extra_bits_per_period = kWrenchBitsPerPeriod + kImuBitsPerPeriod;
  bus1.extra_bits_per_period = kWrenchBitsPerPeriod;
  EXPECT_NEAR(worst_case_load(bus0), 2676.0 / 5000.0, 1e-12);  // 53.5 %
  EXPECT_NEAR(worst_case_load(bus1), 2311.0 / 5000.0, 1e-12);  // 46.2 %
  EXPECT_LE(worst_case_load(bus0), 0.60);
}

TEST(SensorFrames, wrench_bytes_are_the_documented_layout) {
  WrenchSample s;
  s.force[0] = 1.5, s.force[1] = -2.0, s.force[2] = 600.04;  // 0.1 N: 15, -20, 6000
  s.torque[0] = 0.5, s.torque[1] = -30.0, s.torque[2] = 1.234;  // 0.01 N m: 50, -3000, 123
  CanFrame f[kWrenchFrames];
  ASSERT_EQ(encode_wrench(kRightFootSensorNode, s, f), FrameStatus::ok);
  EXPECT_EQ(f[0].id, 0x1A8u);
  EXPECT_EQ(f[0].dlc, 8);
  EXPECT_EQ(get_i16(f[0].data), 15);
  EXPECT_EQ(get_i16(f[0].data + 2), -20);
  EXPECT_EQ(get_i16(f[0].data + 4), 6000);
  EXPECT_EQ(get_i16(f[0].data + 6), 50);
  EXPECT_EQ(f[1].id, 0x2A8u);
  EXPECT_EQ(f[1].dlc, 4);
  EXPECT_EQ(get_i16(f[1].data), -3000);
  EXPECT_EQ(get_i16(f[1].data + 2), 123);
  // hand-written frames decode to the same values
  WrenchSample d;
  std::uint8_t node = 0;
  int part = -1;
  ASSERT_EQ(decode_wrench_part(frame(0x1A8, {15, 0, 0xEC, 0xFF, 0x70, 0x17, 50, 0}), node, part, d), FrameStatus::ok);
  EXPECT_EQ(node, kRightFootSensorNode);
  EXPECT_EQ(part, 0);
  EXPECT_DOUBLE_EQ(d.force[1], -2.0);
  EXPECT_DOUBLE_EQ(d.force[2], 600.0);
  ASSERT_EQ(decode_wrench_part(frame(0x2A8, {0x48, 0xF4, 123, 0}), node, part, d), FrameStatus::ok);
  EXPECT_EQ(part, 1);
  EXPECT_DOUBLE_EQ(d.torque[1], -30.0);
  EXPECT_DOUBLE_EQ(d.torque[2], 1.23);
}

TEST(SensorFrames, round_trips_within_half_a_count_and_saturates) {
  std::uint32_t state = 12345u;
  auto uniform = [&](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (state >> 8) / 16777216.0;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    WrenchSample w;
    ImuSample m;
    for (int i = 0; i < 3; ++i) {
      w.force[i] = uniform(-3000.0, 3000.0);
      w.torque[i] = uniform(-300.0, 300.0);
      m.angular_velocity[i] = uniform(-30.0, 30.0);
      m.linear_acceleration[i] = uniform(-300.0, 300.0);
    }
    for (double& q : m.orientation_wxyz) q = uniform(-1.0, 1.0);
    CanFrame wf[kWrenchFrames], mf[kImuFrames];
    ASSERT_EQ(encode_wrench(kLeftFootSensorNode, w, wf), FrameStatus::ok);
    ASSERT_EQ(encode_imu(kImuNode, m, mf), FrameStatus::ok);
    WrenchSample wd;
    ImuSample md;
    std::uint8_t node = 0;
    int part = -1, parts = 0;
    for (const CanFrame& f : wf) {
      ASSERT_EQ(decode_wrench_part(f, node, part, wd), FrameStatus::ok);
      parts |= 1 << part;
      EXPECT_EQ(node, kLeftFootSensorNode);
    }
    EXPECT_EQ(parts, 3);
    parts = 0;
    for (const CanFrame& f : mf) {
      ASSERT_EQ(decode_imu_part(f, node, part, md), FrameStatus::ok);
      parts |= 1 << part;
      EXPECT_EQ(node, kImuNode);
    }
    EXPECT_EQ(parts, 7);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::fabs(wd.force[i] - w.force[i]), 0.5 / kForceScale + 1e-12);
      EXPECT_LE(std::fabs(wd.torque[i] - w.torque[i]), 0.5 / kTorqueScale + 1e-12);
      EXPECT_LE(std::fabs(md.angular_velocity[i] - m.angular_velocity[i]), 0.5 / kGyroScale + 1e-12);
      EXPECT_LE(std::fabs(md.linear_acceleration[i] - m.linear_acceleration[i]), 0.5 / kAccelScale + 1e-12);
    }
    for (int i = 0; i < 4; ++i)
      EXPECT_LE(std::fabs(md.orientation_wxyz[i] - m.orientation_wxyz[i]), 0.5 / kQuaternionScale + 1e-12);
  }
  // beyond the range: the field's end, with the sign
  WrenchSample big;
  big.force[0] = 1e6, big.force[1] = -1e6, big.torque[2] = 400.0;
  CanFrame f[kWrenchFrames];
  ASSERT_EQ(encode_wrench(kRightFootSensorNode, big, f), FrameStatus::ok);
  EXPECT_EQ(get_i16(f[0].data), 32767);
  EXPECT_EQ(get_i16(f[0].data + 2), -32767);
  EXPECT_EQ(get_i16(f[1].data + 2), 32767);
}

TEST(SensorFrames, non_finite_samples_and_malformed_frames_are_refused) {
  CanFrame f[kImuFrames];
  for (int field = 0; field < 6; ++field) {
    WrenchSample w;
    (field < 3 ? w.force[field] : w.torque[field - 3]) = std::numeric_limits<double>::quiet_NaN();
    f[0].id = 0x123;
    EXPECT_EQ(encode_wrench(kRightFootSensorNode, w, f), FrameStatus::bad_value);
    EXPECT_EQ(f[0].id, 0x123u) << "no frame written";
  }
  ImuSample m;
  m.orientation_wxyz[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_imu(kImuNode, m, f), FrameStatus::bad_value);
  m = ImuSample{};
  m.linear_acceleration[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_imu(kImuNode, m, f), FrameStatus::bad_value);

  WrenchSample w;
  w.force[2] = 42.0;
  std::uint8_t node = 0;
  int part = -1;
  EXPECT_EQ(decode_wrench_part(frame(0x1A8, {1, 2, 3}), node, part, w), FrameStatus::wrong_dlc);
  EXPECT_EQ(decode_wrench_part(frame(0x2A8, {1, 2, 3, 4, 5, 6}), node, part, w), FrameStatus::wrong_dlc);
  EXPECT_EQ(decode_wrench_part(frame(0x3A8, {1, 2, 3, 4, 5, 6}), node, part, w), FrameStatus::wrong_id);
  EXPECT_EQ(decode_wrench_part(frame(0x728, {5}), node, part, w), FrameStatus::wrong_id);
  CanFrame remote = frame(0x1A8, {0, 0, 0, 0, 0, 0, 0, 0});
  remote.remote = true;
  EXPECT_EQ(decode_wrench_part(remote, node, part, w), FrameStatus::not_data);
  EXPECT_EQ(w.force[2], 42.0) << "a refused frame leaves the sample unchanged";
  EXPECT_EQ(part, -1);
  ImuSample d;
  EXPECT_EQ(decode_imu_part(frame(0x3AA, {1, 2, 3, 4, 5, 6, 7, 8}), node, part, d), FrameStatus::wrong_dlc);
  EXPECT_EQ(decode_imu_part(frame(0x4AA, {1, 2, 3, 4, 5, 6}), node, part, d), FrameStatus::wrong_id);
  EXPECT_EQ(d.orientation_wxyz[0], 1.0);
}

}  // namespace
}  // namespace walkreach::canopen
