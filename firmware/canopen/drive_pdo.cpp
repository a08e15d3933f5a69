#include "firmware/canopen/drive_pdo.hpp"

#include <cmath>

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {

CanFrame encode_rpdo1(std::uint8_t node_id, const DriveCommand& c) {
  CanFrame f;
  f.id = kRpdo1Base + node_id;
  f.dlc = 6;
  put_u16(f.data, c.x6040_controlword);
  put_i32(f.data + 2, c.x607a_target_position);
  return f;
}

FrameStatus decode_rpdo1(const CanFrame& f, std::uint8_t& node_id, DriveCommand& out) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id <= kRpdo1Base || f.id > kRpdo1Base + kMaxNodeId) return FrameStatus::wrong_id;
  if (f.dlc != 6) return FrameStatus::wrong_dlc;
  node_id = static_cast<std::uint8_t>(f.id - kRpdo1Base);
  out.x6040_controlword = get_u16(f.data);
  out.x607a_target_position = get_i32(f.data + 2);
  return FrameStatus::ok;
}

CanFrame encode_tpdo1(std::uint8_t node_id, const DriveFeedback& fb) {
  CanFrame f;
  f.id = kTpdo1Base + node_id;
  f.dlc = 8;
  put_u16(f.data, fb.x6041_statusword);
  put_i32(f.data + 2, fb.x6064_position_actual);
  put_i16(f.data + 6, fb.x6077_torque_actual);
  return f;
}

FrameStatus decode_tpdo1(const CanFrame& f, std::uint8_t& node_id, DriveFeedback& out) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  if (f.id <= kTpdo1Base || f.id > kTpdo1Base + kMaxNodeId) return FrameStatus::wrong_id;
  if (f.dlc != 8) return FrameStatus::wrong_dlc;
  node_id = static_cast<std::uint8_t>(f.id - kTpdo1Base);
  out.x6041_statusword = get_u16(f.data);
  out.x6064_position_actual = get_i32(f.data + 2);
  out.x6077_torque_actual = get_i16(f.data + 6);
  return FrameStatus::ok;
}

FrameStatus radians_to_counts(double radians, std::int32_t& counts) {
  if (!std::isfinite(radians)) return FrameStatus::bad_value;
  const double c = std::round(radians * kCountsPerRadian);
  if (c > 2147483647.0) counts = 2147483647;
  else if (c < -2147483648.0) counts = -2147483647 - 1;
  else counts = static_cast<std::int32_t>(c);
  return FrameStatus::ok;
}

}  // namespace walkreach::canopen
