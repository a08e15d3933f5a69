// docs/walkreach.dbc (node bus) and docs/walkreach_drives.dbc (drive buses) against the
// firmware codecs: every documented message exists with the
// codec's id and DLC, and decoding the codec's frames with the DBC's signal definitions
// (Intel byte order, start bit, length, sign, factor) gives back the encoded values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/sensor_pdo.hpp"

namespace walkreach::canopen {
namespace {

struct Signal {
  int start, length;
  bool is_signed;
  double factor, offset;
};
struct Message {
  std::string name;
  int dlc;
  std::map<std::string, Signal> signals;
};

std::map<std::uint32_t, Message> load_dbc(const char* path) {
  std::ifstream in(path);
  std::map<std::uint32_t, Message> msgs;
  std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) \w+)");
  std::regex sg(R"(^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([-\d.eE]+),([-\d.eE]+)\))");
  std::string line;
  std::uint32_t current = 0xFFFFFFFF;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, bo)) {
      current = static_cast<std::uint32_t>(std::stoul(m[1]));
      msgs[current] = Message{m[2], std::stoi(m[3]), {}};
    } else if (std::regex_search(line, m, sg) && current != 0xFFFFFFFF) {
      msgs[current].signals[m[1]] =
          Signal{std::stoi(m[2]), std::stoi(m[3]), m[4] == "-", std::stod(m[5]), std::stod(m[6])};
    }
  }
  return msgs;
}

double decode(const Signal& s, const CanFrame& f) {
  std::uint64_t raw = 0;
  for (int i = 0; i < 8; ++i) raw |= static_cast<std::uint64_t>(f.data[i]) << (8 * i);
  std::uint64_t v = s.length == 64 ? raw : (raw >> s.start) & ((1ull << s.length) - 1);
  double x;
  if (s.is_signed && s.length < 64 && (v >> (s.length - 1)) & 1) x = static_cast<double>(static_cast<std::int64_t>(v) - (1ll << s.length));
  else x = static_cast<double>(v);
  return x * s.factor + s.offset;
}

// One DBC per network: the node bus, the drive buses.
const std::map<std::uint32_t, Message>& node_dbc() {
  static const auto m = load_dbc(WALKREACH_DBC_DIR "/walkreach.dbc");
  return m;
}
const std::map<std::uint32_t, Message>& drive_dbc() {
  static const auto m = load_dbc(WALKREACH_DBC_DIR "/walkreach_drives.dbc");
  return m;
}

double sig_in(const std::map<std::uint32_t, Message>& msgs, std::uint32_t id, const std::string& name,
              const CanFrame& f) {
  EXPECT_TRUE(msgs.count(id)) << "no message " << id;
  const Message& m = msgs.at(id);
  EXPECT_EQ(m.dlc, f.dlc) << m.name;
  EXPECT_TRUE(m.signals.count(name)) << m.name << " has no " << name;
  return decode(m.signals.at(name), f);
}
double sig(std::uint32_t id, const std::string& name, const CanFrame& f) { return sig_in(node_dbc(), id, name, f); }
double dsig(std::uint32_t id, const std::string& name, const CanFrame& f) { return sig_in(drive_dbc(), id, name, f); }

TEST(Dbc, node_frames_decode_to_what_the_codecs_encoded) {
  ASSERT_EQ(node_dbc().size(), 9u);
  ASSERT_EQ(drive_dbc().size(), 2u + 4u * 30u + 2u * kWrenchFrames + kImuFrames);  // NMT, SYNC, 4 per drive, the sensor nodes
  CanFrame g;
  ASSERT_EQ(encode_goal(hal::Goal{2.5, -0.1, 0.2, 77}, g), FrameStatus::ok);
  EXPECT_NEAR(sig(kGoalId, "distance", g), 2.5, 1e-9);
  EXPECT_NEAR(sig(kGoalId, "lateral", g), -0.1, 1e-9);
  EXPECT_NEAR(sig(kGoalId, "depth", g), 0.2, 1e-9);
  EXPECT_EQ(sig(kGoalId, "sequence", g), 77);

  const CanFrame c = encode_command(NodeCommand::posture, 1);
  EXPECT_EQ(sig(kCommandId, "command", c), 1);
  EXPECT_EQ(sig(kCommandId, "argument", c), 1);

  const CanFrame s = encode_status(NodeStatus{3, RobotFault::heartbeat_lost, 13, 2, 4242,
                                              kFlagHasGoal | kFlagSlotB | kFlagFlashBusy | kFlagModelActive, 9});
  EXPECT_EQ(sig(kStatusId, "state", s), 3);
  EXPECT_EQ(sig(kStatusId, "fault", s), 1);
  EXPECT_EQ(sig(kStatusId, "fault_node", s), 13);
  EXPECT_EQ(sig(kStatusId, "step_index", s), 2);
  EXPECT_EQ(sig(kStatusId, "goal_sequence", s), 4242);
  EXPECT_EQ(sig(kStatusId, "has_goal", s), 1);
  EXPECT_EQ(sig(kStatusId, "table_active", s), 0);
  EXPECT_EQ(sig(kStatusId, "slot_b", s), 1);
  EXPECT_EQ(sig(kStatusId, "flash_busy", s), 1);
  EXPECT_EQ(sig(kStatusId, "posture_moving", s), 0);
  EXPECT_EQ(sig(kStatusId, "model_active", s), 1);
  EXPECT_EQ(sig(kStatusId, "counter", s), 9);

  const CanFrame r = encode_reject(RejectReport{RejectReason::rate_limited, 8, 0x210, 500, 12345});
  EXPECT_EQ(sig(kRejectId, "reason", r), 18);
  EXPECT_EQ(sig(kRejectId, "rejected_dlc", r), 8);
  EXPECT_EQ(sig(kRejectId, "rejected_id", r), 0x210);
  EXPECT_EQ(sig(kRejectId, "rejected_sequence", r), 500);
  EXPECT_EQ(sig(kRejectId, "reject_total", r), 12345);

  const CanFrame t = encode_telemetry(NodeTelemetry{-123, 456, 5003, 7});
  EXPECT_NEAR(sig(kTelemetryId, "zmp_x", t), -0.0123, 1e-12);
  EXPECT_NEAR(sig(kTelemetryId, "zmp_y", t), 0.0456, 1e-12);
  EXPECT_EQ(sig(kTelemetryId, "tick_period", t), 5003);
  EXPECT_EQ(sig(kTelemetryId, "late_ticks", t), 7);

  const CanFrame fl = encode_flash(FlashReport{5, 0, 1, 2, 0xA1DC3809u});
  EXPECT_EQ(sig(kFlashId, "flash_status", fl), 5);
  EXPECT_EQ(sig(kFlashId, "active_slot", fl), 1);
  EXPECT_EQ(sig(kFlashId, "program", fl), 1);
  EXPECT_EQ(sig(kFlashId, "generation", fl), 2);
  const CanFrame fm = encode_flash(FlashReport{16, 0, 0xFF, 0, 0, 2});
  EXPECT_EQ(sig(kFlashId, "flash_status", fm), 16);
  EXPECT_EQ(sig(kFlashId, "active_slot", fm), 15);  // none
  EXPECT_EQ(sig(kFlashId, "program", fm), 2);
  EXPECT_EQ(sig(kFlashId, "active_crc", fl), static_cast<double>(0xA1DC3809u));
}

TEST(Dbc, every_drive_has_rpdo1_tpdo1_emcy_heartbeat_with_the_codec_layout) {
  for (std::uint8_t node = 1; node <= 30; ++node) {
    const std::string n = std::to_string(node);
    const CanFrame r = encode_rpdo1(node, DriveCommand{0x000F, -453800});
    EXPECT_EQ(dsig(r.id, "controlword_" + n, r), 15);
    EXPECT_NEAR(dsig(r.id, "target_position_" + n, r), -0.4538, 1e-9);
    const CanFrame t = encode_tpdo1(node, DriveFeedback{0x1237, 872700, -25});
    EXPECT_EQ(dsig(t.id, "statusword_" + n, t), 0x1237);
    EXPECT_NEAR(dsig(t.id, "position_actual_" + n, t), 0.8727, 1e-9);
    EXPECT_EQ(dsig(t.id, "torque_actual_" + n, t), -25);
    EXPECT_TRUE(drive_dbc().count(kEmcyBase + node));
    EXPECT_TRUE(drive_dbc().count(kHeartbeatBase + node));
  }
}

TEST(Dbc, sensor_nodes_have_the_codec_layout) {
  const char* side[2] = {"right", "left"};
  const std::uint8_t nodes[2] = {kRightFootSensorNode, kLeftFootSensorNode};
  for (int k = 0; k < 2; ++k) {
    WrenchSample w;
    w.force[0] = -12.3, w.force[1] = 45.6, w.force[2] = 612.7;
    w.torque[0] = -3.21, w.torque[1] = 28.44, w.torque[2] = -0.57;
    CanFrame f[kWrenchFrames];
    ASSERT_EQ(encode_wrench(nodes[k], w, f), FrameStatus::ok);
    const std::string s = side[k];
    EXPECT_NEAR(dsig(f[0].id, "ft_force_x_" + s, f[0]), -12.3, 1e-9);
    EXPECT_NEAR(dsig(f[0].id, "ft_force_y_" + s, f[0]), 45.6, 1e-9);
    EXPECT_NEAR(dsig(f[0].id, "ft_force_z_" + s, f[0]), 612.7, 1e-9);
    EXPECT_NEAR(dsig(f[0].id, "ft_torque_x_" + s, f[0]), -3.21, 1e-9);
    EXPECT_NEAR(dsig(f[1].id, "ft_torque_y_" + s, f[1]), 28.44, 1e-9);
    EXPECT_NEAR(dsig(f[1].id, "ft_torque_z_" + s, f[1]), -0.57, 1e-9);
  }
  ImuSample m;
  m.orientation_wxyz[0] = 0.9987, m.orientation_wxyz[1] = -0.0123, m.orientation_wxyz[2] = 0.0456, m.orientation_wxyz[3] = 0.0078;
  m.angular_velocity[0] = 0.123, m.angular_velocity[1] = -1.5, m.angular_velocity[2] = 0.004;
  m.linear_acceleration[0] = 0.31, m.linear_acceleration[1] = -0.2, m.linear_acceleration[2] = 9.81;
  CanFrame f[kImuFrames];
  ASSERT_EQ(encode_imu(kImuNode, m, f), FrameStatus::ok);
  const char* q[4] = {"imu_quat_w", "imu_quat_x", "imu_quat_y", "imu_quat_z"};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(dsig(f[0].id, q[i], f[0]), m.orientation_wxyz[i], 0.5 / kQuaternionScale + 1e-12);
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dsig(f[1].id, std::string("imu_gyro_") + axis[i], f[1]), m.angular_velocity[i], 1e-9);
    EXPECT_NEAR(dsig(f[2].id, std::string("imu_accel_") + axis[i], f[2]), m.linear_acceleration[i], 1e-9);
  }
}

}  // namespace
}  // namespace walkreach::canopen
