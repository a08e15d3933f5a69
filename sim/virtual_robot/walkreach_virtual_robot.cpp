// walkreach-virtual-robot: the far end of the bus. The simulated HRP-2 as 30 virtual CiA 402
// drives and 3 sensor nodes on vcan, one process for every bus (docs/can.md "The virtual
// robot"). It is not a HAL backend: the controller's HAL (hal/socketcan) talks to it as it
// would to the robot. Each drive is a CANopen slave: NMT, boot-up and heartbeat producer,
// expedited SDO server (0x6060, 0x1017), RPDO1 in / TPDO1 out on SYNC, the CiA 402 device
// state machine (firmware/canopen/cia402.hpp), EMCY on a fault. Two robots behind the drives:
//   --robot ode    (the default) the ODE-simulated HRP-2 (sim/), stepped in lockstep with the
//                  SYNC frames: each new SYNC period = 5 physics steps of 1 ms; the
//                  simulation is the time base. TPDO1 position and torque are the simulated
//                  servos'; the targets latched at SYNC go to set_targets.
//   --robot servo  first-order, velocity-limited position servos (the hal/mock model) on the
//                  wall clock: no physics, no sensors' loads.
//
//   walkreach-virtual-robot [--buses vcan0,vcan1,vcan2,vcan3] [--robot ode|servo] [--initial half-sitting|zero]
//                 [--seconds S] [--silence-node N --silence-at S] [--fault-node N --fault-at S]
//                 [--report FILE] [--rt-priority P]
// --silence-at and --fault-at count seconds from the first NMT start (the controller's
// start-up done).
// Exits on SIGINT/SIGTERM or after --seconds, writing the report (JSON: per-bus frame
// counts and measured load, frames missing, final joint positions; nlohmann/json, a
// non-finite value written as null: docs/host.md "Files the tools write").
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "hal/linux/arg_list.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/realtime.hpp"
#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cia402.hpp"
#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/sensor_pdo.hpp"
#include "firmware/model/hrp2_robot.hpp"
#include "hal/socketcan/can_socket.hpp"
#include "hal/socketcan/socketcan_hal.hpp"

#include <exception>
#include <memory>

#include "sim/hrp2.hpp"
#include "sim/simulation.hpp"

namespace {

using namespace walkreach;
using canopen::CanFrame;
using canopen::Cia402State;
using canopen::NmtState;

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::uint64_t now_us() { return linux_support::monotonic_us(); }

using model::kHrp2JointNames;

struct VirtualDrive {
  int bus = 0;
  std::uint8_t node = 0;
  NmtState nmt = NmtState::pre_operational;
  Cia402State state = Cia402State::not_ready_to_switch_on;
  std::uint16_t controlword = 0;
  std::uint16_t previous_controlword = 0;
  std::int8_t mode = 0;              // 0x6060; the drives power up in no mode
  std::uint16_t heartbeat_ms = 100;  // 0x1017
  std::uint64_t next_heartbeat_us = 0;
  std::uint64_t last_heartbeat_us = 0;     // when the last heartbeat went out (0: none yet)
  std::uint64_t max_heartbeat_gap_us = 0;  // longest interval between two heartbeats sent
  std::int32_t rpdo_target = 0;      // [inc] last RPDO1
  bool rpdo_since_sync = false;
  double q = 0.0, dq = 0.0, q_ref = 0.0, tau = 0.0;
  double hold_q = 0.0;     // ODE robot: position held while not operation enabled
  bool holding = true;
  std::uint64_t last_sync_us = 0;
  bool silent = false;
  bool fault_pending = false;
  std::uint64_t rpdo_received = 0, syncs_without_rpdo = 0;
  std::uint32_t transitions = 0;  // bit n: transition n taken at least once
};

struct Bus {
  hal::CanSocket socket;
  std::uint64_t rx_frames = 0, tx_frames = 0, bits = 0, syncs = 0;
  std::uint64_t first_sync_us = 0, last_sync_us = 0, bits_at_first_sync = 0;
  std::uint64_t worst_bits = 0;
};

constexpr int kJoints = 30;
constexpr double kServoTimeConstant = 0.02;  // [s]
constexpr double kVelocityLimit = 3.0;       // [rad/s]
constexpr double kStiffness = 300.0;         // [N m/rad] torque estimate
constexpr double kRatedTorque = 300.0;       // [N m] 0x6076

VirtualDrive g_drives[kJoints];
// Longest time the drives' loop was not scheduled (poll wakes at least every 2 ms): on the
// one virtual CPU of UML the drives share the CPU with the controller under test, and a
// drive that does not run sends no heartbeat (docs/can.md "Virtual drives: walkreach-virtual-robot").
std::uint64_t g_max_loop_gap_us = 0;
std::uint64_t g_started_us = 0;  // first NMT start: fault injection times count from here
Bus g_buses[4];
int g_bus_count = 4;

// The sensor nodes (docs/can.md "Sensor nodes"): the ankle F/T sensors and the trunk IMU,
// fed from the ODE robot's sensors and sent on SYNC once NMT-started (the servo robot has
// no physics to measure: its sensor nodes stay silent).
struct SensorNode {
  int bus = 0;
  std::uint8_t node = 0;
  NmtState nmt = NmtState::pre_operational;
  std::uint64_t samples = 0, refused = 0;  // sent; not encodable (non-finite reading)
};
SensorNode g_sensor_nodes[hal::kSensorNodes];
void send(int b, const CanFrame& f);  // queued per bus, below
std::uint64_t g_tpdo_sent = 0, g_tpdo_send_dropped = 0;  // drives' TPDO1 taken by the kernel / refused (queue full)
std::uint64_t g_sensor_frames_sent = 0, g_sensor_frames_dropped = 0;  // the sensor nodes' TPDO1-3, the same

// The ODE robot: one simulation for all 30 drives. Buffers are sized at start: nothing is
// allocated per SYNC (sim::Simulation::step() allocates nothing either).
struct OdeRobot {
  std::unique_ptr<sim::Simulation> sim;
  int steps_per_period = 5;      // 5 ms SYNC period / 1 ms physics step
  double period_s = 0.005;
  double targets[kJoints] = {};  // latched at each drive's SYNC, applied at the next period
  std::uint64_t periods = 0;     // control periods simulated
  double min_waist = 1e9, max_tilt = 0.0;
  std::uint64_t step_us_sum = 0, step_us_max = 0;
  bool fell_reported = false;
};
OdeRobot* g_ode = nullptr;

// The scene from the goals (--scene-from-goals, docs/can.md "The virtual robot's scene"):
// the world places the cabinet where each goal the controller accepts says it is. A GOAL
// frame seen on the node bus is kept with the true pelvis pose at that moment; when STATUS
// shows its sequence as the active goal, the cabinet moves there (the goal is relative to
// the pelvis when it arrives). The task is then judged on the simulation's ground truth.
struct PendingGoal {
  hal::Goal goal{};
  double x = 0.0, y = 0.0, yaw = 0.0;  // true pelvis when the frame was seen
  bool used = false;
};
struct TaskTruth {
  bool enabled = false;
  PendingGoal pending[8];
  int next_pending = 0;
  int placed_sequence = -1, placements = 0;
  double cabinet[3] = {};  // drawer distance (world x), lateral (world y), depth
  bool grasped = false;
  double handle_error = -1.0;   // left hand to handle when the grasp closed [m]
  double object_closest = -1.0; // smallest right hand to object distance after the placement [m]
  double drawer_opening = 0.0;
  double fall_time = -1.0;
  FILE* log = nullptr;  // per period: wall time, sim time, measured ZMP in the pelvis frame, the true pelvis,
                        // both hands in the pelvis frame (z above the ground), the grasps, the drawer opening
};
TaskTruth g_task;

// Each placement and how its task went (the report's "placement_log", for runs of many goals:
// the soak). A placement's outcome is closed when the next placement is made or the report
// written. Fixed capacity: placements beyond it are counted, not recorded.
struct PlacementRecord {
  int sequence = 0;
  double sim_time = 0.0;
  double cabinet[2] = {};     // world x, y
  double pelvis[3] = {};      // true pelvis x, y, yaw when the goal frame was seen
  bool grasped = false;
  double handle_error = -1.0, object_closest = -1.0, drawer_opening = 0.0;
};
constexpr int kMaxPlacementRecords = 1024;
PlacementRecord g_placement_log[kMaxPlacementRecords];

void close_placement(const TaskTruth& t) {
  if (t.placements == 0 || t.placements > kMaxPlacementRecords) return;
  PlacementRecord& r = g_placement_log[t.placements - 1];
  r.grasped = t.grasped, r.handle_error = t.handle_error, r.object_closest = t.object_closest;
  r.drawer_opening = t.drawer_opening;
}

void pelvis_pose(const sim::SimSensors& sn, double& x, double& y, double& yaw) {
  const Eigen::Vector3d heading = sn.root_pose.linear().col(0);
  yaw = std::atan2(heading.y(), heading.x());
  x = sn.root_pose.translation().x(), y = sn.root_pose.translation().y();
}

void task_after_period() {
  sim::Simulation& s = *g_ode->sim;
  const sim::SimSensors& sn = s.sensors();
  TaskTruth& t = g_task;
  if (sn.fell && t.fall_time < 0.0) t.fall_time = sn.time;
  if (t.log != nullptr) {
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    double x, y, yaw;
    pelvis_pose(sn, x, y, yaw);
    const double c = std::cos(yaw), sy = std::sin(yaw);
    const auto in_pelvis = [&](const Eigen::Vector3d& p, double out[3]) {
      const double rx = p.x() - x, ry = p.y() - y;
      out[0] = c * rx + sy * ry, out[1] = -sy * rx + c * ry, out[2] = p.z();
    };
    double zmp[3], hand_r[3], hand_l[3];
    in_pelvis(Eigen::Vector3d(sn.zmp_measured.x(), sn.zmp_measured.y(), 0.0), zmp);
    const sim::SimConfig& sc = s.config();
    in_pelvis(s.frame_pose(sc.hand_frames[0]).translation(), hand_r);
    in_pelvis(s.frame_pose(sc.hand_frames[1]).translation(), hand_l);
    std::fprintf(t.log, "%.6f,%.3f,%.5f,%.5f,%.1f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.4f\n",
                 static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec), sn.time, zmp[0], zmp[1],
                 sn.vertical_force, x, y, yaw, hand_r[0], hand_r[1], hand_r[2], hand_l[0], hand_l[1], hand_l[2],
                 sn.grasping[0] ? 1 : 0, sn.grasping[1] ? 1 : 0, s.scene().drawer_opening);
    std::fflush(t.log);  // read while the run goes on (a test's goal from the true pelvis)
  }
  if (!t.enabled || t.placements == 0) return;
  const sim::SimConfig& c = s.config();
  const sim::Scene& scene = s.scene();
  t.drawer_opening = std::max(t.drawer_opening, scene.drawer_opening);
  if (sn.grasping[1] && !t.grasped) {
    t.grasped = true;
    t.handle_error = (s.frame_pose(c.hand_frames[1]).translation() - scene.handle_position).norm();
  }
  const double d = (s.frame_pose(c.hand_frames[0]).translation() - scene.object_position).norm();
  if (t.object_closest < 0.0 || d < t.object_closest) t.object_closest = d;
}

// A frame on the node bus: GOAL kept with the pelvis pose; STATUS may place the cabinet.
void on_node_frame(const CanFrame& f) {
  TaskTruth& t = g_task;
  if (!t.enabled || f.extended || f.remote) return;
  const sim::SimSensors& sn = g_ode->sim->sensors();
  if (f.id == canopen::kGoalId) {
    PendingGoal& p = t.pending[t.next_pending];
    if (canopen::decode_goal(f, p.goal) != canopen::FrameStatus::ok) return;
    t.next_pending = (t.next_pending + 1) % 8;
    pelvis_pose(sn, p.x, p.y, p.yaw);
    p.used = false;
    return;
  }
  canopen::NodeStatus status;
  if (f.id != canopen::kStatusId || canopen::decode_status(f, status) != canopen::FrameStatus::ok) return;
  if (!(status.flags & canopen::kFlagHasGoal) || status.goal_sequence == t.placed_sequence) return;
  for (PendingGoal& p : t.pending) {
    if (p.used || p.goal.sequence != status.goal_sequence || !std::isfinite(p.goal.drawer_distance_m)) continue;
    const double c = std::cos(p.yaw), sy = std::sin(p.yaw);
    const double x = p.x + c * p.goal.drawer_distance_m - sy * p.goal.lateral_offset_m;
    const double y = p.y + sy * p.goal.drawer_distance_m + c * p.goal.lateral_offset_m;
    // the cabinet faces the robot as it stood when the goal was seen (the goal carries no
    // orientation: the drawer is ahead of the pelvis, its front square to the heading)
    if (g_ode->sim->move_scene(x, y, p.goal.object_depth_m, p.yaw)) {
      close_placement(t);
      p.used = true;
      t.placed_sequence = status.goal_sequence;
      ++t.placements;
      t.cabinet[0] = x, t.cabinet[1] = y, t.cabinet[2] = p.goal.object_depth_m;
      t.object_closest = -1.0;
      // the task starts again at the new place (the drawer closed there; no hand grasps:
      // move_scene refuses while one does)
      t.grasped = false, t.handle_error = -1.0, t.drawer_opening = 0.0;
      if (t.placements <= kMaxPlacementRecords) {
        PlacementRecord& r = g_placement_log[t.placements - 1];
        r = PlacementRecord{};
        r.sequence = status.goal_sequence, r.sim_time = sn.time, r.cabinet[0] = x, r.cabinet[1] = y;
        r.pelvis[0] = p.x, r.pelvis[1] = p.y, r.pelvis[2] = p.yaw;
      }
      std::fprintf(stderr, "walkreach-virtual-robot: goal %u placed the cabinet at x %.3f m, y %.3f m (pelvis %.3f, %.3f at the goal)\n",
                   status.goal_sequence, x, y, p.x, p.y);
    }
    return;
  }
}

// One control period: the latched targets, ramped over the period (CSP interpolation), then
// steps_per_period physics steps. Simulation enabled while any drive is operation enabled;
// a drive that is not holds the position it had when it left operation enabled.
void ode_period() {
  OdeRobot& r = *g_ode;
  sim::Simulation& s = *r.sim;
  bool any_enabled = false;
  for (const VirtualDrive& d : g_drives) any_enabled |= !d.holding;
  const std::uint64_t t0 = now_us();
  s.set_enabled(any_enabled);
  s.set_targets(r.targets, r.period_s);
  for (int k = 0; k < r.steps_per_period; ++k)
    if (!s.step()) break;
  const std::uint64_t dt = now_us() - t0;
  r.step_us_sum += dt;
  if (dt > r.step_us_max) r.step_us_max = dt;
  ++r.periods;
  const sim::SimSensors& sn = s.sensors();
  for (int j = 0; j < kJoints; ++j) {
    const double q = sn.q[static_cast<std::size_t>(j)];
    g_drives[j].dq = sn.dq[static_cast<std::size_t>(j)];
    g_drives[j].q = q;
    g_drives[j].tau = sn.tau[static_cast<std::size_t>(j)];
  }
  if (sn.waist_height < r.min_waist) r.min_waist = sn.waist_height;
  if (sn.trunk_tilt > r.max_tilt) r.max_tilt = sn.trunk_tilt;
  task_after_period();
  if (sn.fell && !r.fell_reported) {
    r.fell_reported = true;
    std::fprintf(stderr, "walkreach-virtual-robot: the simulated robot fell at %.3f s (waist %.3f m, tilt %.3f rad)\n", sn.time,
                 sn.waist_height, sn.trunk_tilt);
  }
}

// The sensor nodes of bus b: this period's F/T and IMU readings of the simulation.
void send_sensor_frames(int b) {
  const sim::SimSensors& sn = g_ode->sim->sensors();
  for (int k = 0; k < hal::kSensorNodes; ++k) {
    SensorNode& node = g_sensor_nodes[k];
    if (node.bus != b || node.nmt != NmtState::operational) continue;
    CanFrame frames[canopen::kImuFrames];
    int n = 0;
    canopen::FrameStatus st;
    if (k < 2) {
      canopen::WrenchSample w;
      for (int a = 0; a < 3; ++a) {
        w.force[a] = sn.ft[static_cast<std::size_t>(k)].force[a];
        w.torque[a] = sn.ft[static_cast<std::size_t>(k)].torque[a];
      }
      st = canopen::encode_wrench(node.node, w, frames);
      n = canopen::kWrenchFrames;
    } else {
      canopen::ImuSample m;
      m.orientation_wxyz[0] = sn.imu_orientation.w(), m.orientation_wxyz[1] = sn.imu_orientation.x();
      m.orientation_wxyz[2] = sn.imu_orientation.y(), m.orientation_wxyz[3] = sn.imu_orientation.z();
      for (int a = 0; a < 3; ++a) {
        m.angular_velocity[a] = sn.imu_angular_velocity[a];
        m.linear_acceleration[a] = sn.imu_linear_acceleration[a];
      }
      st = canopen::encode_imu(node.node, m, frames);
      n = canopen::kImuFrames;
    }
    if (st != canopen::FrameStatus::ok) {
      ++node.refused;
      continue;
    }
    for (int i = 0; i < n; ++i) send(b, frames[i]);
    ++node.samples;
  }
}

// Receive buffers of the main loop, per bus (a backlog of up to kRxBatches batches).
constexpr int kRxBatches = 16;
CanFrame g_rx[4][kRxBatches * hal::CanSocket::kBatch];
int g_rx_count[4] = {}, g_rx_next[4] = {};

CanFrame g_queue[4][hal::CanSocket::kBatch];
int g_queued[4] = {};

// Frames are queued per bus and sent with one sendmmsg (flush_all): under UML and qemu a
// system call costs tens of microseconds.
void flush_all() {
  for (int b = 0; b < g_bus_count; ++b) {
    if (g_queued[b] == 0) continue;
    const int sent = g_buses[b].socket.send_batch(g_queue[b], g_queued[b]);
    // TPDOs are counted when the kernel took them, and apart when it had no room: a frame
    // lost between the two ends is then told from one never sent (docs/can.md).
    canopen::count_function(g_queue[b], g_queued[b], sent, canopen::kTpdo1Base, g_tpdo_sent, g_tpdo_send_dropped);
    // the sensor nodes' frames apart: TPDO1 above counts the drives' only
    for (int i = 0; i < g_queued[b]; ++i) {
      const std::uint8_t id = static_cast<std::uint8_t>(g_queue[b][i].id & 0x7Fu);
      const std::uint32_t function = g_queue[b][i].id & 0x780u;
      bool sensor = false;
      for (const SensorNode& n : g_sensor_nodes) sensor |= n.node == id && n.bus == b;
      if (!sensor || (function != canopen::kTpdo1Base && function != canopen::kTpdo2Base && function != canopen::kTpdo3Base))
        continue;
      if (function == canopen::kTpdo1Base) --(i < sent ? g_tpdo_sent : g_tpdo_send_dropped);
      ++(i < sent ? g_sensor_frames_sent : g_sensor_frames_dropped);
    }
    for (int i = 0; i < sent; ++i) {
      ++g_buses[b].tx_frames;
      g_buses[b].bits += canopen::exact_frame_bits(g_queue[b][i]);
      g_buses[b].worst_bits += canopen::worst_case_frame_bits(g_queue[b][i].dlc);
    }
    g_queued[b] = 0;
  }
}

void send(int b, const CanFrame& f) {
  if (g_queued[b] == hal::CanSocket::kBatch) flush_all();
  g_queue[b][g_queued[b]++] = f;
}

void boot(VirtualDrive& d) {
  d.nmt = NmtState::pre_operational;
  send(d.bus, canopen::encode_heartbeat(d.node, NmtState::boot_up));
  d.next_heartbeat_us = now_us() + d.heartbeat_ms * 1000ull;
}

void sdo_reply(VirtualDrive& d, std::uint8_t cmd, std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  CanFrame f;
  f.id = canopen::kSdoTxBase + d.node;
  f.dlc = 8;
  f.data[0] = cmd;
  canopen::put_u16(f.data + 1, index);
  f.data[3] = sub;
  canopen::put_u32(f.data + 4, value);
  send(d.bus, f);
}

void on_sdo(VirtualDrive& d, const CanFrame& f) {
  if (f.dlc != 8) return;
  const std::uint8_t cmd = f.data[0];
  const std::uint16_t index = canopen::get_u16(f.data + 1);
  const std::uint8_t sub = f.data[3];
  if ((cmd & 0xE3) != 0x23) return sdo_reply(d, 0x80, index, sub, 0x05040001);  // only expedited download
  const std::uint32_t value = canopen::get_u32(f.data + 4);
  if (index == canopen::x6060_modes_of_operation && sub == 0) {
    if (static_cast<std::int8_t>(value) != canopen::kModeCyclicSynchronousPosition)
      return sdo_reply(d, 0x80, index, sub, 0x06090030);  // value range exceeded: CSP only
    d.mode = static_cast<std::int8_t>(value);
    return sdo_reply(d, 0x60, index, sub, 0);
  }
  if (index == 0x1017 && sub == 0) {
    d.heartbeat_ms = static_cast<std::uint16_t>(value);
    return sdo_reply(d, 0x60, index, sub, 0);
  }
  sdo_reply(d, 0x80, index, sub, 0x06020000);  // object does not exist
}

// TPDO1 after a SYNC: statusword, position actual, torque actual [per mille of rated].
void send_tpdo1(VirtualDrive& d) {
  canopen::DriveFeedback fb;
  fb.x6041_statusword = canopen::encode_statusword(d.state);
  // A non-finite simulated position (a diverged simulation) sends no TPDO1: the controller
  // counts it missing instead of reading a made-up position.
  if (canopen::radians_to_counts(d.q, fb.x6064_position_actual) != canopen::FrameStatus::ok) return;
  const double permille = std::clamp(std::round(d.tau / kRatedTorque * 1000.0), -32767.0, 32767.0);
  fb.x6077_torque_actual = static_cast<std::int16_t>(permille);
  send(d.bus, canopen::encode_tpdo1(d.node, fb));
}

void on_sync(int b, std::uint64_t t) {
  Bus& bus = g_buses[b];
  if (bus.syncs == 0) {
    bus.first_sync_us = t;
    bus.bits_at_first_sync = bus.bits;
  }
  ++bus.syncs;
  bus.last_sync_us = t;
  // Lockstep: the first SYNC of period n (on whichever bus) advances the simulation from
  // SYNC n-1 to SYNC n with the targets latched at n-1; the other buses' SYNC n find it done.
  if (g_ode != nullptr) {
    // Period n (SYNC n-1 to SYNC n) is simulated when some bus has seen SYNC n and every bus
    // has latched its targets at SYNC n-1 (Bus::syncs counts the SYNCs seen on a bus; this
    // bus's drives latch the SYNC just counted below, after the advance).
    std::uint64_t fewest = bus.syncs - 1, most = bus.syncs;
    for (int k = 0; k < g_bus_count; ++k)
      if (k != b) fewest = std::min(fewest, g_buses[k].syncs), most = std::max(most, g_buses[k].syncs);
    while (g_ode->periods + 1 < most && g_ode->periods + 1 <= fewest) ode_period();
    send_sensor_frames(b);
  }
  for (VirtualDrive& d : g_drives) {
    if (d.bus != b || d.silent || d.nmt != NmtState::operational) continue;
    // CiA 402 on SYNC: the controlword and target of the last RPDO1 take effect.
    std::uint8_t transition = 0;
    d.state = canopen::device_step(d.state, d.controlword, d.previous_controlword, d.fault_pending, transition);
    if (d.state == Cia402State::fault_reaction_active)  // 13 -> 14 completes at once here
      d.state = canopen::device_step(d.state, d.controlword, d.previous_controlword, false, transition);
    if (transition) d.transitions |= 1u << transition;
    if (d.fault_pending) {
      canopen::Emergency e;
      e.node_id = d.node;
      e.error_code = 0x8611;  // following error
      e.error_register = 0x81;
      send(d.bus, canopen::encode_emcy(e));
      d.fault_pending = false;
    }
    d.previous_controlword = d.controlword;
    if (!d.rpdo_since_sync) ++d.syncs_without_rpdo;
    d.rpdo_since_sync = false;
    if (g_ode != nullptr) {
      const bool enabled =
          d.state == Cia402State::operation_enabled && d.mode == canopen::kModeCyclicSynchronousPosition;
      if (enabled) {
        d.q_ref = canopen::counts_to_radians(d.rpdo_target);
        d.holding = false;
      } else {
        if (!d.holding) d.hold_q = d.q;  // left operation enabled: hold here (brakes)
        d.holding = true;
        d.q_ref = d.hold_q;
      }
      g_ode->targets[&d - g_drives] = d.q_ref;
      send_tpdo1(d);
      continue;
    }
    double dt = d.last_sync_us ? static_cast<double>(t - d.last_sync_us) * 1e-6 : 0.0;
    if (dt > 0.05) dt = 0.05;
    d.last_sync_us = t;
    if (d.state == Cia402State::operation_enabled && d.mode == canopen::kModeCyclicSynchronousPosition) {
      d.q_ref = canopen::counts_to_radians(d.rpdo_target);
    } else {
      d.q_ref = d.q;  // no power / no CSP: hold (brakes)
    }
    if (dt > 0.0) {
      double step = (1.0 - std::exp(-dt / kServoTimeConstant)) * (d.q_ref - d.q);
      const double max_step = kVelocityLimit * dt;
      if (step > max_step) step = max_step;
      if (step < -max_step) step = -max_step;
      d.q += step;
      d.dq = step / dt;
    }
    d.tau = kStiffness * (d.q_ref - d.q);
    send_tpdo1(d);
  }
}

VirtualDrive* drive_for(int b, std::uint8_t node) {
  for (VirtualDrive& d : g_drives)
    if (d.bus == b && d.node == node) return &d;
  return nullptr;
}

void on_frame(int b, const CanFrame& f, std::uint64_t t) {
  ++g_buses[b].rx_frames;
  g_buses[b].bits += canopen::exact_frame_bits(f);
  g_buses[b].worst_bits += canopen::worst_case_frame_bits(f.dlc);
  if (f.extended || f.remote) return;
  if (f.id == canopen::kSyncId && f.dlc == 0) return on_sync(b, t);
  canopen::NmtCommand command;
  std::uint8_t node = 0;
  if (canopen::decode_nmt(f, command, node) == canopen::FrameStatus::ok) {
    for (SensorNode& n : g_sensor_nodes) {
      if (n.bus != b || (node != 0 && node != n.node)) continue;
      if (command == canopen::NmtCommand::start) n.nmt = NmtState::operational;
      else if (command == canopen::NmtCommand::stop) n.nmt = NmtState::stopped;
      else n.nmt = NmtState::pre_operational;
    }
    for (VirtualDrive& d : g_drives) {
      if (d.bus != b || d.silent || (node != 0 && node != d.node)) continue;
      switch (command) {
        case canopen::NmtCommand::start:
          d.nmt = NmtState::operational;
          if (g_started_us == 0) g_started_us = now_us();
          break;
        case canopen::NmtCommand::stop: d.nmt = NmtState::stopped; break;
        case canopen::NmtCommand::enter_pre_operational: d.nmt = NmtState::pre_operational; break;
        case canopen::NmtCommand::reset_node:
          d.state = Cia402State::not_ready_to_switch_on;
          d.mode = 0;
          boot(d);
          break;
        case canopen::NmtCommand::reset_communication: boot(d); break;
      }
    }
    return;
  }
  canopen::DriveCommand c;
  if (canopen::decode_rpdo1(f, node, c) == canopen::FrameStatus::ok) {
    VirtualDrive* d = drive_for(b, node);
    if (d == nullptr || d->silent) return;
    ++d->rpdo_received;  // counted as received in any state: frames lost = sent - received
    if (d->nmt != NmtState::operational) return;
    d->controlword = c.x6040_controlword;
    d->rpdo_target = c.x607a_target_position;
    d->rpdo_since_sync = true;
    return;
  }
  if ((f.id & 0x780u) == canopen::kSdoRxBase) {
    VirtualDrive* d = drive_for(b, static_cast<std::uint8_t>(f.id - canopen::kSdoRxBase));
    if (d != nullptr && !d->silent && d->nmt != NmtState::stopped) on_sdo(*d, f);
  }
}

void send_heartbeats(std::uint64_t t) {
  for (VirtualDrive& d : g_drives) {
    if (!d.silent && d.heartbeat_ms > 0 && t >= d.next_heartbeat_us) {
      send(d.bus, canopen::encode_heartbeat(d.node, d.nmt));
      if (d.last_heartbeat_us != 0 && t - d.last_heartbeat_us > d.max_heartbeat_gap_us)
        d.max_heartbeat_gap_us = t - d.last_heartbeat_us;
      d.last_heartbeat_us = t;
      d.next_heartbeat_us += d.heartbeat_ms * 1000ull;
      if (d.next_heartbeat_us < t) d.next_heartbeat_us = t + d.heartbeat_ms * 1000ull;
    }
  }
}

int split_buses(char* list, const char** names) { return linux_support::split_list(list, names, 4); }

// A number for the report: null when not finite (NaN is not JSON).
nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

void write_report(const char* path, std::uint64_t started_us) {
  using Json = nlohmann::ordered_json;
  Json report;
  report["seconds"] = number_or_null(static_cast<double>(now_us() - started_us) * 1e-6);
  Json buses = Json::array();
  for (int b = 0; b < g_bus_count; ++b) {
    const Bus& bus = g_buses[b];
    const double window = static_cast<double>(bus.last_sync_us - bus.first_sync_us) * 1e-6;
    // Measured load over the SYNC window: exact stuffed bits of every frame seen or sent.
    const double load = window > 0.1 ? static_cast<double>(bus.bits - bus.bits_at_first_sync) / (window * 1e6) : 0.0;
    int drives = 0;
    for (const VirtualDrive& d : g_drives) drives += d.bus == b;
    buses.push_back({{"name", bus.socket.name()},
                     {"drives", drives},
                     {"rx_frames", bus.rx_frames},
                     {"tx_frames", bus.tx_frames},
                     {"syncs", bus.syncs},
                     {"sync_rate_hz", number_or_null(window > 0 ? static_cast<double>(bus.syncs - 1) / window : 0.0)},
                     {"measured_load", number_or_null(load)},
                     {"rx_overflow", bus.socket.rx_overflow()},
                     {"tx_dropped", bus.socket.tx_dropped()}});
  }
  report["buses"] = buses;
  std::uint64_t rpdo = 0, missing = 0;
  for (const VirtualDrive& d : g_drives) rpdo += d.rpdo_received, missing += d.syncs_without_rpdo;
  report["rpdo_received"] = rpdo;
  report["tpdo_sent"] = g_tpdo_sent;
  report["tpdo_send_dropped"] = g_tpdo_send_dropped;
  report["sensor_frames_sent"] = g_sensor_frames_sent;
  report["sensor_frames_send_dropped"] = g_sensor_frames_dropped;
  report["syncs_without_rpdo"] = missing;
  // Producer side of the heartbeat: the longest interval between two heartbeats a drive
  // sent (before it was silenced) and the longest gap of the drives' loop.
  std::uint64_t hb_gap = 0;
  int hb_gap_node = 0;
  for (const VirtualDrive& d : g_drives)
    if (d.max_heartbeat_gap_us > hb_gap) hb_gap = d.max_heartbeat_gap_us, hb_gap_node = d.node;
  report["max_heartbeat_interval_us"] = hb_gap;
  report["max_heartbeat_interval_node"] = hb_gap_node;
  report["max_loop_gap_us"] = g_max_loop_gap_us;
  Json sensors = Json::array();
  static const char* const kSensorNames[hal::kSensorNodes] = {"right_ankle_ft", "left_ankle_ft", "trunk_imu"};
  for (int k = 0; k < hal::kSensorNodes; ++k)
    sensors.push_back({{"name", kSensorNames[k]},
                       {"node", g_sensor_nodes[k].node},
                       {"bus", g_sensor_nodes[k].bus},
                       {"samples_sent", g_sensor_nodes[k].samples},
                       {"samples_refused", g_sensor_nodes[k].refused}});
  report["sensor_nodes"] = sensors;
  report["robot"] = "servo";
  if (g_ode != nullptr) {
    const sim::SimSensors& sn = g_ode->sim->sensors();
    const double periods = static_cast<double>(g_ode->periods);
    report["robot"] = "ode";
    report["ode"] = {
        {"periods", g_ode->periods},
        {"physics_steps", g_ode->sim->step_count()},
        {"sim_time", number_or_null(sn.time)},
        {"waist_height", number_or_null(sn.waist_height)},
        {"min_waist_height", number_or_null(g_ode->periods ? g_ode->min_waist : sn.waist_height)},
        {"trunk_tilt", number_or_null(sn.trunk_tilt)},
        {"max_trunk_tilt", number_or_null(g_ode->max_tilt)},
        {"fell", sn.fell},
        {"vertical_force", number_or_null(sn.vertical_force)},
        {"zmp_measured", {number_or_null(sn.zmp_measured.x()), number_or_null(sn.zmp_measured.y())}},
        {"period_compute_us_mean", number_or_null(periods > 0 ? static_cast<double>(g_ode->step_us_sum) / periods : 0.0)},
        {"period_compute_us_max", g_ode->step_us_max}};
    if (g_task.enabled) {
      const TaskTruth& t = g_task;
      auto metres = [](double v) { return v < 0.0 ? Json(nullptr) : number_or_null(v); };
      report["task"] = {{"placements", t.placements},
                        {"goal_sequence", t.placed_sequence},
                        {"cabinet", {number_or_null(t.cabinet[0]), number_or_null(t.cabinet[1]), number_or_null(t.cabinet[2])}},
                        {"handle_grasped", t.grasped},
                        {"hand_error_handle_m", metres(t.handle_error)},
                        {"object_closest_m", metres(t.object_closest)},
                        {"drawer_opening_m", number_or_null(t.drawer_opening)},
                        {"fall_time_s", metres(t.fall_time)}};
      close_placement(t);
      Json log = Json::array();
      for (int i = 0; i < std::min(t.placements, kMaxPlacementRecords); ++i) {
        const PlacementRecord& r = g_placement_log[i];
        log.push_back({{"goal_sequence", r.sequence},
                       {"sim_time_s", number_or_null(r.sim_time)},
                       {"cabinet", {number_or_null(r.cabinet[0]), number_or_null(r.cabinet[1])}},
                       {"pelvis_at_goal", {number_or_null(r.pelvis[0]), number_or_null(r.pelvis[1]), number_or_null(r.pelvis[2])}},
                       {"handle_grasped", r.grasped},
                       {"hand_error_handle_m", metres(r.handle_error)},
                       {"object_closest_m", metres(r.object_closest)},
                       {"drawer_opening_m", number_or_null(r.drawer_opening)}});
      }
      report["task"]["placement_log"] = log;
      report["task"]["placements_not_recorded"] = std::max(0, t.placements - kMaxPlacementRecords);
    }
  }
  Json joints = Json::array();
  for (int j = 0; j < kJoints; ++j) {
    const VirtualDrive& d = g_drives[j];
    joints.push_back({{"name", kHrp2JointNames[j]},
                      {"node", d.node},
                      {"bus", d.bus},
                      {"q", number_or_null(d.q)},
                      {"target", number_or_null(d.q_ref)},
                      {"rpdo_target", number_or_null(canopen::counts_to_radians(d.rpdo_target))},
                      {"tau", number_or_null(d.tau)},
                      // the ODE servo's stiffness [N m/rad]: |q - target| <= |tau| / kp is the
                      // servo's static deflection under its load (null: servo model, no load)
                      {"kp", g_ode != nullptr ? number_or_null(g_ode->sim->config().servos[static_cast<std::size_t>(j)].kp)
                                              : Json(nullptr)},
                      {"state", canopen::name(d.state)},
                      {"mode", d.mode},
                      {"transitions", d.transitions}});
  }
  report["joints"] = joints;
  const std::string text = report.dump(2) + "\n";
  FILE* out = path ? std::fopen(path, "w") : stdout;
  if (out == nullptr) {
    std::fprintf(stderr, "walkreach-virtual-robot: cannot write the report %s\n", path);
    return;
  }
  std::fputs(text.c_str(), out);
  if (out != stdout) std::fclose(out);
}

int usage() {
  std::fprintf(stderr,
               "usage: walkreach-virtual-robot [--buses IF0,IF1,IF2,IF3] [--robot ode|servo] [--initial half-sitting|zero]\n"
               "                     [--seconds S] [--silence-node N --silence-at S] [--fault-node N --fault-at S]\n"
               "                     [--report FILE] [--rt-priority P]\n"
               "                     [--scene-from-goals --node-bus IF] [--truth-log FILE]   (ODE robot only)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  static const linux_support::OptionSpec kOptions[] = {
      {"buses", true},       {"robot", true},        {"initial", true},    {"seconds", true},
      {"silence-node", true}, {"silence-at", true},  {"fault-node", true}, {"fault-at", true},
      {"report", true},      {"rt-priority", true},     {"node-bus", true},   {"scene-from-goals", false},
      {"truth-log", true},
  };
  linux_support::ArgList args(argc, argv, kOptions, static_cast<int>(sizeof kOptions / sizeof kOptions[0]));
  static char bus_list[256];  // split in place below
  std::snprintf(bus_list, sizeof bus_list, "%s", args.value("buses", "vcan0,vcan1,vcan2,vcan3"));
  const char* names[4] = {};
  const char* report = args.value("report");
  const char* initial = args.value("initial", "half-sitting");
  const char* robot = args.value("robot", "ode");
  const bool zero = std::strcmp(initial, "zero") == 0;
  const bool ode = std::strcmp(robot, "ode") == 0;
  double seconds = 0.0, silence_at = 0.0, fault_at = 0.0;
  long rt_priority = 0, silence_node = 0, fault_node = 0;
  args.number("seconds", seconds);
  args.integer("rt-priority", rt_priority);
  args.integer("silence-node", silence_node);
  args.number("silence-at", silence_at);
  args.integer("fault-node", fault_node);
  args.number("fault-at", fault_at);
  args.refuse_unless("silence-at", args.has("silence-node"), "needs --silence-node");
  args.refuse_unless("fault-at", args.has("fault-node"), "needs --fault-node");
  args.refuse_unless("scene-from-goals", args.has("node-bus") && ode, "needs --node-bus and --robot ode");
  args.refuse_unless("truth-log", ode, "needs --robot ode");
  args.refuse_unless("node-bus", args.has("scene-from-goals"), "needs --scene-from-goals");
  if (!args.ok()) {
    std::fprintf(stderr, "walkreach-virtual-robot: %s\n", args.error());
    return usage();
  }
  if (!zero && std::strcmp(initial, "half-sitting") != 0) {
    std::fprintf(stderr, "walkreach-virtual-robot: --initial: '%s' is not half-sitting or zero\n", initial);
    return usage();
  }
  if (!ode && std::strcmp(robot, "servo") != 0) {
    std::fprintf(stderr, "walkreach-virtual-robot: --robot: '%s' is not ode or servo\n", robot);
    return usage();
  }
  g_bus_count = split_buses(bus_list, names);
  if (g_bus_count < 1) {
    std::fprintf(stderr, "walkreach-virtual-robot: --buses: no bus in '%s'\n", bus_list);
    return usage();
  }

  static hal::SocketCanConfig map;
  hal::hrp2_default_bus_map(map);
  for (int j = 0; j < kJoints; ++j) {
    VirtualDrive& d = g_drives[j];
    d.bus = map.joint_bus[j] % g_bus_count;
    d.node = map.joint_node[j];
    d.q = zero ? 0.0 : model::kHrp2HalfSitting[j];
    d.q_ref = d.q;
  }
  for (int k = 0; k < hal::kSensorNodes; ++k) {
    g_sensor_nodes[k].bus = map.sensor_bus[k] % g_bus_count;
    g_sensor_nodes[k].node = map.sensor_node[k];
  }
  static OdeRobot ode_robot;
  if (ode) {
    try {
      sim::SimConfig config = sim::hrp2_config();
      if (zero) config.initial_q.assign(kJoints, 0.0);
      if (args.has("scene-from-goals")) {  // built far ahead; the first accepted goal moves it
        config.scene.enabled = true;
        config.scene.drawer_distance = 6.0;
      }
      ode_robot.sim = std::make_unique<sim::Simulation>(config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "walkreach-virtual-robot: ODE robot: %s\n", e.what());
      return 1;
    }
    const double steps = 0.005 / ode_robot.sim->config().physics_dt;
    ode_robot.steps_per_period = static_cast<int>(std::lround(steps));
    ode_robot.sim->set_enabled(false);  // power-on: switch on disabled, the servos hold the posture
    const sim::SimSensors& sn = ode_robot.sim->sensors();
    for (int j = 0; j < kJoints; ++j) {
      VirtualDrive& d = g_drives[j];
      d.q = d.q_ref = d.hold_q = ode_robot.targets[j] = sn.q[static_cast<std::size_t>(j)];
      d.tau = sn.tau[static_cast<std::size_t>(j)];
    }
    g_ode = &ode_robot;
    g_task.enabled = args.has("scene-from-goals");
    if (args.has("truth-log")) {
      g_task.log = std::fopen(args.value("truth-log"), "w");
      if (g_task.log == nullptr) {
        std::fprintf(stderr, "walkreach-virtual-robot: cannot write %s\n", args.value("truth-log"));
        return 1;
      }
      std::fprintf(g_task.log, "wall_time_s,sim_time_s,zmp_pelvis_x_m,zmp_pelvis_y_m,vertical_force_N,pelvis_x_m,pelvis_y_m,pelvis_yaw_rad,"
                   "hand_r_x_m,hand_r_y_m,hand_r_z_m,hand_l_x_m,hand_l_y_m,hand_l_z_m,grasp_r,grasp_l,drawer_opening_m\n");
    }
  }
  const hal::CanFilter filters[] = {
      {canopen::kNmtId, 0x7FF}, {canopen::kSyncId, 0x7FF}, {canopen::kRpdo1Base, 0x780}, {canopen::kSdoRxBase, 0x780}};
  for (int b = 0; b < g_bus_count; ++b) {
    if (!g_buses[b].socket.open(names[b], filters, 4)) {
      std::fprintf(stderr, "walkreach-virtual-robot: cannot open %s: %s\n", names[b], std::strerror(errno));
      return 1;
    }
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (rt_priority > 0) {  // the drives are hardware: nothing on the host may starve them
    const linux_support::RealtimeStatus rt = linux_support::enter_realtime(static_cast<int>(rt_priority));
    if (rt != linux_support::RealtimeStatus::ok)
      std::fprintf(stderr, "walkreach-virtual-robot: no real-time set-up (%s)\n", linux_support::name(rt));
  }
  const std::uint64_t started = now_us();
  for (VirtualDrive& d : g_drives) boot(d);  // power-on: boot-up message, pre-operational
  for (VirtualDrive& d : g_drives) {
    std::uint8_t transition = 0;
    d.state = canopen::device_step(d.state, 0, 0, false, transition);  // 1: initialisation done
  }
  std::fprintf(stderr, "walkreach-virtual-robot: %d virtual CiA 402 drives on %d buses (", kJoints, g_bus_count);
  for (int b = 0; b < g_bus_count; ++b) std::fprintf(stderr, "%s%s", b ? "," : "", names[b]);  // strtok split the list
  std::fprintf(stderr, "), %s\n", ode ? "ODE robot (lockstep with SYNC, 5 physics steps per period)" : "servo model");

  static hal::CanSocket node_socket;
  const bool observe_node = args.has("node-bus");
  if (observe_node) {
    const hal::CanFilter node_filters[] = {{canopen::kGoalId, 0x7FF}, {canopen::kStatusId, 0x7FF}};
    if (!node_socket.open(args.value("node-bus"), node_filters, 2)) {
      std::fprintf(stderr, "walkreach-virtual-robot: cannot open %s: %s\n", args.value("node-bus"), std::strerror(errno));
      return 1;
    }
  }
  // the node bus's GOAL and STATUS frames, as many as are queued (non-blocking)
  const auto read_node_bus = []() {
    CanFrame frames[hal::CanSocket::kBatch];
    int n = 0;
    while ((n = node_socket.receive_batch(frames, hal::CanSocket::kBatch)) > 0) {
      for (int i = 0; i < n; ++i) on_node_frame(frames[i]);
      if (n < hal::CanSocket::kBatch) break;
    }
  };
  pollfd fds[5];
  for (int b = 0; b < g_bus_count; ++b) fds[b] = pollfd{g_buses[b].socket.fd(), POLLIN, 0};
  const int n_fds = g_bus_count + (observe_node ? 1 : 0);
  if (observe_node) fds[g_bus_count] = pollfd{node_socket.fd(), POLLIN, 0};
  std::uint64_t last_loop_us = now_us();
  while (!g_stop) {
    const std::uint64_t t = now_us();
    if (t - last_loop_us > g_max_loop_gap_us) g_max_loop_gap_us = t - last_loop_us;
    last_loop_us = t;
    const double elapsed = static_cast<double>(t - started) * 1e-6;
    if (seconds > 0.0 && elapsed >= seconds) break;
    const double since_start = g_started_us ? static_cast<double>(t - g_started_us) * 1e-6 : -1.0;
    for (VirtualDrive& d : g_drives) {
      if (silence_node == d.node && !d.silent && since_start >= silence_at) {
        d.silent = true;
        std::fprintf(stderr, "walkreach-virtual-robot: node %d (%s) goes silent at %.2f s\n", d.node, kHrp2JointNames[d.node - 1],
                     elapsed);
      }
      if (fault_node == d.node && since_start >= fault_at) {
        d.fault_pending = true;
        fault_node = 0;
        std::fprintf(stderr, "walkreach-virtual-robot: node %d (%s) faults at %.2f s\n", d.node, kHrp2JointNames[d.node - 1],
                     elapsed);
      }
    }
    send_heartbeats(t);
    flush_all();
    const int ready = poll(fds, static_cast<nfds_t>(n_fds), 2);
    if (ready <= 0) continue;
    if (observe_node && (fds[g_bus_count].revents & POLLIN)) read_node_bus();
    // Every bus's frames read first, then handled period by period across the buses: bus
    // b's frames up to and including its next SYNC, then the next bus's. With a backlog of
    // several SYNCs (the drives starved while the controller overran), handling one bus's
    // whole backlog first would advance the ODE robot over periods for which the other
    // buses' drives had not latched their targets yet: the left leg a few periods behind
    // the right (docs/can.md "Virtual drives: walkreach-virtual-robot").
    int queued_total = 0;
    for (int b = 0; b < g_bus_count; ++b) {
      g_rx_count[b] = g_rx_next[b] = 0;
      if (!(fds[b].revents & POLLIN)) continue;
      for (int round = 0; round < kRxBatches; ++round) {
        const int n = g_buses[b].socket.receive_batch(g_rx[b] + g_rx_count[b], hal::CanSocket::kBatch);
        g_rx_count[b] += n;
        if (n < hal::CanSocket::kBatch) break;
      }
      queued_total += g_rx_count[b];
    }
    const std::uint64_t t_rx = now_us();
    while (queued_total > 0) {
      for (int b = 0; b < g_bus_count; ++b) {
        while (g_rx_next[b] < g_rx_count[b]) {
          const CanFrame& f = g_rx[b][g_rx_next[b]++];
          --queued_total;
          on_frame(b, f, t_rx);
          if (f.id == canopen::kSyncId && !f.extended && !f.remote) break;  // the next bus's period
        }
      }
      // A backlog of SYNCs costs an ODE period each: the heartbeats must not wait for it.
      send_heartbeats(now_us());
      // Nor the node bus: a goal is placed from the true pelvis of the period simulated when
      // it came, the period whose TPDOs the controller's odometry had then. Read once per
      // backlog (up to 100 periods of drive frames), a goal sent during a burst was placed
      // from the pelvis tens of periods later than the controller took it (docs/can.md
      // "Virtual drives: walkreach-virtual-robot").
      if (observe_node) read_node_bus();
    }
    flush_all();
  }
  flush_all();
  // Frames still queued in the kernel were received: count them before reporting.
  for (int b = 0; b < g_bus_count; ++b) {
    CanFrame frames[hal::CanSocket::kBatch];
    int n = 0;
    while ((n = g_buses[b].socket.receive_batch(frames, hal::CanSocket::kBatch)) > 0)
      for (int i = 0; i < n; ++i) on_frame(b, frames[i], now_us());
  }
  write_report(report, started);
  if (g_task.log != nullptr) std::fclose(g_task.log);
  std::fprintf(stderr, "walkreach-virtual-robot: stopped\n");
  return 0;
}
