#include "firmware/canopen/sensor_pdo.hpp"

#include <cmath>

#include "firmware/canopen/cob_id.hpp"

namespace walkreach::canopen {
namespace {

std::int16_t saturate(double v, double scale) {
  const double c = std::round(v * scale);
  if (c > 32767.0) return 32767;
  if (c < -32767.0) return -32767;  // -32768 is left unused (symmetric range)
  return static_cast<std::int16_t>(c);
}

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

CanFrame frame(std::uint32_t base, std::uint8_t node, std::uint8_t dlc) {
  CanFrame f;
  f.id = base + node;
  f.dlc = dlc;
  return f;
}

// The function (0: TPDO1, 1: TPDO2, 2: TPDO3) and node of a sensor frame, or -1.
int part_of(const CanFrame& f, std::uint8_t& node) {
  const std::uint32_t bases[3] = {kTpdo1Base, kTpdo2Base, kTpdo3Base};
  for (int p = 0; p < 3; ++p)
    if (is_function(f.id, bases[p])) {
      node = static_cast<std::uint8_t>(f.id - bases[p]);
      return p;
    }
  return -1;
}

}  // namespace

FrameStatus encode_wrench(std::uint8_t node, const WrenchSample& s, CanFrame out[kWrenchFrames]) {
  if (!all_finite(s.force, 3) || !all_finite(s.torque, 3)) return FrameStatus::bad_value;
  out[0] = frame(kTpdo1Base, node, 8);
  for (int i = 0; i < 3; ++i) put_i16(out[0].data + 2 * i, saturate(s.force[i], kForceScale));
  put_i16(out[0].data + 6, saturate(s.torque[0], kTorqueScale));
  out[1] = frame(kTpdo2Base, node, 4);
  put_i16(out[1].data, saturate(s.torque[1], kTorqueScale));
  put_i16(out[1].data + 2, saturate(s.torque[2], kTorqueScale));
  return FrameStatus::ok;
}

FrameStatus encode_imu(std::uint8_t node, const ImuSample& s, CanFrame out[kImuFrames]) {
  if (!all_finite(s.orientation_wxyz, 4) || !all_finite(s.angular_velocity, 3) || !all_finite(s.linear_acceleration, 3))
    return FrameStatus::bad_value;
  out[0] = frame(kTpdo1Base, node, 8);
  for (int i = 0; i < 4; ++i) put_i16(out[0].data + 2 * i, saturate(s.orientation_wxyz[i], kQuaternionScale));
  out[1] = frame(kTpdo2Base, node, 6);
  out[2] = frame(kTpdo3Base, node, 6);
  for (int i = 0; i < 3; ++i) {
    put_i16(out[1].data + 2 * i, saturate(s.angular_velocity[i], kGyroScale));
    put_i16(out[2].data + 2 * i, saturate(s.linear_acceleration[i], kAccelScale));
  }
  return FrameStatus::ok;
}

FrameStatus decode_wrench_part(const CanFrame& f, std::uint8_t& node, int& part, WrenchSample& s) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  const int p = part_of(f, node);
  if (p < 0 || p > 1) return FrameStatus::wrong_id;
  if (f.dlc != (p == 0 ? 8 : 4)) return FrameStatus::wrong_dlc;
  part = p;
  if (p == 0) {
    for (int i = 0; i < 3; ++i) s.force[i] = get_i16(f.data + 2 * i) / kForceScale;
    s.torque[0] = get_i16(f.data + 6) / kTorqueScale;
  } else {
    s.torque[1] = get_i16(f.data) / kTorqueScale;
    s.torque[2] = get_i16(f.data + 2) / kTorqueScale;
  }
  return FrameStatus::ok;
}

FrameStatus decode_imu_part(const CanFrame& f, std::uint8_t& node, int& part, ImuSample& s) {
  if (f.extended || f.remote) return FrameStatus::not_data;
  const int p = part_of(f, node);
  if (p < 0) return FrameStatus::wrong_id;
  if (f.dlc != (p == 0 ? 8 : 6)) return FrameStatus::wrong_dlc;
  part = p;
  if (p == 0) {
    for (int i = 0; i < 4; ++i) s.orientation_wxyz[i] = get_i16(f.data + 2 * i) / kQuaternionScale;
  } else {
    double* v = p == 1 ? s.angular_velocity : s.linear_acceleration;
    const double scale = p == 1 ? kGyroScale : kAccelScale;
    for (int i = 0; i < 3; ++i) v[i] = get_i16(f.data + 2 * i) / scale;
  }
  return FrameStatus::ok;
}

}  // namespace walkreach::canopen
