// Firmware-core image for the bare-metal link check. Every firmware core library is linked
// whole (--whole-archive, no section garbage collection), so every function in them must
// resolve against a runtime without a heap. main() also runs one control tick so the
// image is a real program, not just an archive.
#include "firmware/common/checksum.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "firmware/tables/table.hpp"

namespace {
walkreach::control::Controller g_controller;
walkreach::control::ControllerConfig g_config;
walkreach::hal::SensorFrame g_sensors;
walkreach::hal::JointCommand g_command;
walkreach::tables::TableView g_table;
}  // namespace

int main() {
  using namespace walkreach;
  g_config.joint_count = model::kHrp2JointCount;
  if (g_controller.configure(g_config) != Status::ok) return 1;
  g_sensors.joint_count = model::kHrp2JointCount;
  for (int i = 0; i < model::kHrp2JointCount; ++i) g_sensors.q[i] = model::kHrp2HalfSitting[i];
  if (g_controller.start(g_sensors) != Status::ok) return 1;
  // Sensors without valid joints: the tick holds the posture and says invalid_argument.
  if (g_controller.tick(g_sensors, 5000, 5000, g_command) == Status::not_ready) return 1;
  static const std::uint8_t empty[8] = {};
  if (g_table.parse(empty, sizeof empty) == tables::TableStatus::ok) return 1;  // 8 bytes are no table
  return static_cast<int>(crc32(empty, sizeof empty) & 1u);
}
