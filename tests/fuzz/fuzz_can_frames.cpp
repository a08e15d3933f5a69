// libFuzzer target: every CAN frame decoder (drive PDOs, NMT, heartbeat, EMCY, goal,
// command, status, reject, telemetry, flash) and the controller node's frame handling must
// accept any frame without crashing; a decoded goal holds only finite values or NaN from
// the documented 0x8000 marker; decode(encode(x)) == x for what decodes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/canopen/cia402.hpp"
#include "firmware/canopen/controller_node.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"

using namespace walkreach::canopen;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ControllerNode node;
  static bool configured = false;
  static std::uint64_t now = 0;
  if (!configured) node.configure({}, 0), configured = true;
  // Each 12 bytes: id (2), flags+dlc (1), time step (1), data (8).
  for (std::size_t at = 0; at + 12 <= size; at += 12) {
    CanFrame f;
    f.id = (data[at] | (data[at + 1] << 8)) & 0x7FF;
    f.dlc = data[at + 2] & 0x0F;
    if (f.dlc > 8) f.dlc = 8;
    f.remote = (data[at + 2] & 0x10) != 0;
    f.extended = (data[at + 2] & 0x20) != 0;
    now += data[at + 3] * 100u;
    std::memcpy(f.data, data + at + 4, 8);

    std::uint8_t node_id;
    DriveCommand c;
    if (decode_rpdo1(f, node_id, c) == FrameStatus::ok) {
      const CanFrame back = encode_rpdo1(node_id, c);
      if (std::memcmp(back.data, f.data, 6) != 0) std::abort();
    }
    DriveFeedback fb;
    if (decode_tpdo1(f, node_id, fb) == FrameStatus::ok) {
      (void)decode_statusword(fb.x6041_statusword);
      const CanFrame back = encode_tpdo1(node_id, fb);
      if (std::memcmp(back.data, f.data, 8) != 0) std::abort();
    }
    NmtCommand nc;
    (void)decode_nmt(f, nc, node_id);
    NmtState ns;
    (void)decode_heartbeat(f, node_id, ns);
    Emergency e;
    if (decode_emcy(f, e) == FrameStatus::ok) (void)describe_emcy(e.error_code);
    walkreach::hal::Goal g;
    if (decode_goal(f, g) == FrameStatus::ok) {
      const double v[3] = {g.drawer_distance_m, g.lateral_offset_m, g.object_depth_m};
      for (double x : v)
        if (std::isinf(x) || (!std::isnan(x) && std::fabs(x) > 32.768)) std::abort();
    }
    NodeCommand cmd;
    std::uint8_t arg;
    (void)decode_command(f, cmd, arg);
    NodeStatus st;
    (void)decode_status(f, st);
    RejectReport rr;
    (void)decode_reject(f, rr);
    NodeTelemetry tl;
    (void)decode_telemetry(f, tl);
    FlashReport fr;
    (void)decode_flash(f, fr);
    std::uint8_t transition;
    (void)device_step(static_cast<Cia402State>(f.data[0] % 9), get_u16(f.data + 1), get_u16(f.data + 3),
                      f.data[5] & 1, transition);
    (void)master_step(static_cast<Cia402State>(f.data[6] % 9), static_cast<Cia402Goal>(f.data[7] % 4),
                      f.data[5] & 2, get_u16(f.data + 1));

    const NodeAction a = node.on_frame(f, now);
    if (a.kind == NodeAction::Kind::goal) node.report_verdict(RejectReason::accepted, f, a.goal.sequence);
    CanFrame out[8];
    const int n = node.process(now, {}, {}, {}, out, 8);
    if (n < 0 || n > 8) std::abort();
  }
  return 0;
}
