#include "hal/linux/monotonic_clock.hpp"
#include "hal/socketcan/socketcan_hal.hpp"

#include <poll.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware/canopen/bus_load.hpp"
#include "firmware/canopen/cob_id.hpp"

namespace walkreach::hal {

using canopen::CanFrame;
using canopen::Cia402Goal;
using canopen::Cia402State;
using canopen::FrameStatus;
using canopen::RobotFault;

namespace {

// The first point of the grid from + k period (k >= 1) that is still ahead of now. A loop
// that sleeps to it sleeps in every iteration, also when its iterations overrun: started
// at once instead, overrunning iterations run back to back at the loop's priority and
// starve everything below it on that CPU (docs/can.md "Tick schedule").
std::uint64_t next_grid_point(std::uint64_t from, std::uint64_t now, std::uint64_t period) {
  std::uint64_t next = from + period;
  if (now >= next) next += ((now - next) / period + 1) * period;
  return next;
}

}  // namespace

void hrp2_default_bus_map(SocketCanConfig& c) {
  c.joint_count = 30;
  for (int j = 0; j < 30; ++j) {
    std::uint8_t bus = 0;
    if (j < 6) bus = 0;             // RLEG_JOINT0-5
    else if (j < 12) bus = 1;       // LLEG_JOINT0-5
    else if (j < 14) bus = 0;       // CHEST_JOINT0-1
    else if (j < 16) bus = 1;       // HEAD_JOINT0-1
    else if (j < 23) bus = 2;       // RARM_JOINT0-6
    else bus = 3;                   // LARM_JOINT0-6
    c.joint_bus[j] = bus;
    c.joint_node[j] = static_cast<std::uint8_t>(j + 1);
  }
  c.sensor_bus[0] = 0, c.sensor_node[0] = canopen::kRightFootSensorNode;
  c.sensor_bus[1] = 1, c.sensor_node[1] = canopen::kLeftFootSensorNode;
  c.sensor_bus[2] = 0, c.sensor_node[2] = canopen::kImuNode;
}

SocketCanHal::SocketCanHal(const SocketCanConfig& config) : config_(config) {
  if (config_.bus_count < 1) config_.bus_count = 1;
  if (config_.bus_count > kMaxCanBuses) config_.bus_count = kMaxCanBuses;
  if (config_.joint_count < 0) config_.joint_count = 0;
  if (config_.joint_count > kMaxJoints) config_.joint_count = kMaxJoints;
  for (auto& row : joint_by_node_)
    for (auto& v : row) v = -1;
  for (int j = 0; j < config_.joint_count; ++j) {
    drives_[j].bus = config_.joint_bus[j];
    drives_[j].node = config_.joint_node[j];
    if (drives_[j].bus < config_.bus_count && drives_[j].node >= 1 && drives_[j].node <= canopen::kMaxNodeId)
      joint_by_node_[drives_[j].bus][drives_[j].node] = static_cast<std::int8_t>(j);
    if (!(config_.rated_torque_Nm[j] > 0.0)) config_.rated_torque_Nm[j] = 300.0;
  }
}

std::uint64_t SocketCanHal::now_monotonic_us() const { return linux_support::monotonic_us(); }

void SocketCanHal::sleep_until_us(std::uint64_t t) { linux_support::sleep_until_us(t); }

int SocketCanHal::joint_of(int bus, std::uint8_t node) const {
  if (bus < 0 || bus >= config_.bus_count || node > canopen::kMaxNodeId) return -1;
  return joint_by_node_[bus][node];
}

void SocketCanHal::send(int bus, const CanFrame& frame) {
  if (tx_count_[bus] == CanSocket::kBatch) flush();
  tx_queue_[bus][tx_count_[bus]++] = frame;
}

void SocketCanHal::flush() {
  // One sendmmsg per bus: system calls are what a tick costs under UML and qemu.
  for (int b = 0; b < config_.bus_count; ++b) {
    if (tx_count_[b] == 0) continue;
    const int sent = sockets_[b].send_batch(tx_queue_[b], tx_count_[b]);
    // RPDOs are counted when the kernel took them, and apart when it had no room, so that a
    // frame lost between the two ends can be told from one never sent (docs/can.md).
    canopen::count_function(tx_queue_[b], tx_count_[b], sent, canopen::kRpdo1Base, rpdo_sent_, rpdo_send_dropped_);
    for (int i = 0; i < sent; ++i) bits_[b].tx_bits += canopen::exact_frame_bits(tx_queue_[b][i]);
    tx_count_[b] = 0;
  }
}

void SocketCanHal::send_sync() {
  const CanFrame sync = canopen::encode_sync();
  for (int b = 0; b < config_.bus_count; ++b) send(b, sync);
  flush();
  ++sync_count_;
}

void SocketCanHal::raise(RobotFault fault, std::uint8_t node) {
  if (fault_ != RobotFault::none) return;
  fault_ = fault;
  fault_node_ = node;
  holding_ = true;
}

bool SocketCanHal::handle_sensor(int bus, const CanFrame& f) {
  const std::uint32_t function = f.id & 0x780u;
  if (function != canopen::kTpdo1Base && function != canopen::kTpdo2Base && function != canopen::kTpdo3Base)
    return false;
  const std::uint8_t id = static_cast<std::uint8_t>(f.id & 0x7Fu);
  for (int k = 0; k < kSensorNodes; ++k) {
    if (config_.sensor_node[k] == 0 || config_.sensor_node[k] != id || config_.sensor_bus[k] != bus) continue;
    SensorNode& s = sensors_[k];
    std::uint8_t node = 0;
    int part = -1;
    const bool imu = k == 2;
    const FrameStatus st = imu ? canopen::decode_imu_part(f, node, part, s.imu)
                               : canopen::decode_wrench_part(f, node, part, s.wrench);
    if (st != FrameStatus::ok) {
      ++s.diag.malformed;
      return true;
    }
    ++s.diag.frames;
    // A sample starts with its TPDO1; it is complete when every frame of it came.
    if (part == 0) s.parts = 0;
    s.parts = static_cast<std::uint8_t>(s.parts | (1u << part));
    const std::uint8_t all = imu ? 0x7 : 0x3;
    if (s.parts == all) {
      if (imu) s.imu_latest = s.imu;
      else s.wrench_latest = s.wrench;
      s.parts = 0;
      s.fresh = s.ever = true;
      ++s.diag.samples;
    }
    return true;
  }
  return false;
}

void SocketCanHal::handle(int bus, const CanFrame& f, std::uint64_t now_us) {
  bits_[bus].rx_bits += canopen::exact_frame_bits(f);
  if (f.extended || f.remote) return;
  if (handle_sensor(bus, f)) return;
  const std::uint32_t function = f.id & 0x780u;
  std::uint8_t node = 0;
  if (function == canopen::kTpdo1Base) {
    canopen::DriveFeedback fb;
    if (canopen::decode_tpdo1(f, node, fb) != FrameStatus::ok) return;
    const int j = joint_of(bus, node);
    if (j < 0) return;
    Drive& d = drives_[j];
    d.previous_actual = d.actual;
    d.previous_stamp_us = d.actual_stamp_us;
    d.actual = fb.x6064_position_actual;
    d.torque = fb.x6077_torque_actual;
    d.actual_stamp_us = now_us;
    if (!d.ever) {
      d.previous_actual = d.actual;
      d.previous_stamp_us = now_us;
    }
    d.fresh = true;
    d.ever = true;
    d.diag.statusword = fb.x6041_statusword;
    d.diag.state = canopen::decode_statusword(fb.x6041_statusword);
    ++d.diag.tpdo_received;
    // A drive in fault stops the robot, unless we are resetting it (resume).
    if (lifecycle_ == Lifecycle::active && d.diag.state == Cia402State::fault && !d.fault_reset)
      raise(RobotFault::drive_fault, node);
  } else if (function == canopen::kHeartbeatBase) {
    canopen::NmtState state;
    if (canopen::decode_heartbeat(f, node, state) != FrameStatus::ok || joint_of(bus, node) < 0) return;
    const canopen::HeartbeatEvent e = heartbeat_.on_heartbeat(node, state, now_us);
    if (lifecycle_ != Lifecycle::unconfigured && fault_ == RobotFault::none) {
      if (e.kind == canopen::HeartbeatEventKind::rebooted) raise(RobotFault::drive_rebooted, node);
      if (e.kind == canopen::HeartbeatEventKind::left_operational) raise(RobotFault::drive_left_operational, node);
    }
  } else if (function == canopen::kEmcyBase && f.id != canopen::kSyncId) {
    canopen::Emergency e;
    if (canopen::decode_emcy(f, e) != FrameStatus::ok) return;
    const int j = joint_of(bus, e.node_id);
    if (j < 0) return;
    drives_[j].diag.last_emcy = e.error_code;
    if (e.error_code != 0 && lifecycle_ == Lifecycle::active) raise(RobotFault::drive_fault, e.node_id);
  } else if (function == canopen::kSdoTxBase) {
    const int j = joint_of(bus, static_cast<std::uint8_t>(f.id - canopen::kSdoTxBase));
    if (j < 0 || f.dlc != 8) return;
    if (f.data[0] == 0x60) sdo_pending_ &= ~(1u << j);          // download response
    else if (f.data[0] == 0x80) sdo_failed_ = true, sdo_pending_ &= ~(1u << j);  // abort
  }
}

void SocketCanHal::drain() {
  for (int b = 0; b < config_.bus_count; ++b) {
    // Bounded: a babbling bus cannot hold the tick (the kernel queue absorbs the rest).
    CanFrame frames[CanSocket::kBatch];
    for (int round = 0; round < 4; ++round) {
      const int n = sockets_[b].receive_batch(frames, CanSocket::kBatch);
      // Stamped with a clock read after the receive returned: every frame of the batch
      // was in the queue by then. A clock read before it (the tick's) would date frames
      // that arrived during a stall of this process before the stall (docs/can.md
      // "Supervision").
      const std::uint64_t received_us = now_monotonic_us();
      for (int i = 0; i < n; ++i) handle(b, frames[i], received_us);
      if (n < CanSocket::kBatch) break;
    }
  }
}

bool SocketCanHal::sdo_write_all(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t bytes) {
  // Expedited download (CiA 301 7.2.4.3.3): ccs 1, e = 1, s = 1, n = 4 - bytes.
  sdo_pending_ = 0;
  sdo_failed_ = false;
  for (int j = 0; j < config_.joint_count; ++j) {
    CanFrame f;
    f.id = canopen::kSdoRxBase + drives_[j].node;
    f.dlc = 8;
    f.data[0] = static_cast<std::uint8_t>(0x23 | ((4 - bytes) << 2));
    canopen::put_u16(f.data + 1, index);
    f.data[3] = sub;
    canopen::put_u32(f.data + 4, value);
    send(drives_[j].bus, f);
    sdo_pending_ |= 1u << j;
  }
  flush();
  const std::uint64_t until = now_monotonic_us() + 1000000;
  while (sdo_pending_ != 0 && now_monotonic_us() < until) {
    sleep_until_us(now_monotonic_us() + 2000);
    drain();
  }
  return sdo_pending_ == 0 && !sdo_failed_;
}

HalStatus SocketCanHal::configure() {
  if (lifecycle_ != Lifecycle::unconfigured) return HalStatus::wrong_state;
  const CanFilter filters[] = {
      {canopen::kEmcyBase, 0x780},  {canopen::kTpdo1Base, 0x780},     {canopen::kTpdo2Base, 0x780},
      {canopen::kTpdo3Base, 0x780}, {canopen::kSdoTxBase, 0x780}, {canopen::kHeartbeatBase, 0x780}};
  for (int b = 0; b < config_.bus_count; ++b) {
    if (!sockets_[b].open(config_.bus_names[b], filters, 6)) {
      last_error_ = "cannot open a CAN interface";
      return HalStatus::io_error;
    }
  }
  std::uint8_t nodes[kMaxJoints];
  for (int j = 0; j < config_.joint_count; ++j) nodes[j] = drives_[j].node;
  // The consumer keys on node ids: ids are unique over all buses in the default map.
  if (!heartbeat_.configure(nodes, config_.joint_count, config_.heartbeat_consumer_us)) {
    last_error_ = "bad node map";
    return HalStatus::wrong_state;
  }
  // NMT: reset communication of every node; each answers with a boot-up message.
  for (int b = 0; b < config_.bus_count; ++b) send(b, canopen::encode_nmt(canopen::NmtCommand::reset_communication, 0));
  flush();
  std::uint64_t t = now_monotonic_us();
  const std::uint64_t boot_deadline = t + config_.boot_timeout_us;
  while (!heartbeat_.all_heard() && t < boot_deadline) {
    sleep_until_us(next_grid_point(t, now_monotonic_us(), 5000));
    t = now_monotonic_us();
    drain();
  }
  if (!heartbeat_.all_heard()) {
    last_error_ = "not every drive booted (no boot-up or heartbeat)";
    return HalStatus::timeout;
  }
  if (config_.configure_drives_by_sdo) {
    if (!sdo_write_all(canopen::x6060_modes_of_operation, 0,
                       static_cast<std::uint8_t>(canopen::kModeCyclicSynchronousPosition), 1) ||
        !sdo_write_all(0x1017, 0, config_.heartbeat_producer_ms, 2)) {
      last_error_ = "SDO configuration of a drive failed (0x6060 / 0x1017)";
      return HalStatus::timeout;
    }
  }
  for (int b = 0; b < config_.bus_count; ++b) send(b, canopen::encode_nmt(canopen::NmtCommand::start, 0));
  flush();
  // SYNC until every drive reported its position.
  t = now_monotonic_us();
  const std::uint64_t pdo_deadline = t + 1000000;
  bool all = false;
  while (!all && t < pdo_deadline) {
    send_sync();
    sleep_until_us(next_grid_point(t, now_monotonic_us(), config_.period_us));
    t = now_monotonic_us();
    drain();
    all = true;
    for (int j = 0; j < config_.joint_count; ++j) all = all && drives_[j].ever;
  }
  if (!all) {
    last_error_ = "not every drive sent TPDO1 after NMT start";
    return HalStatus::timeout;
  }
  for (int j = 0; j < config_.joint_count; ++j) {
    drives_[j].target = drives_[j].actual;
    drives_[j].diag.controlword = drives_[j].diag.state == Cia402State::operation_enabled
                                      ? canopen::controlword::kEnableOperation
                                      : canopen::controlword::kDisableVoltage;
  }
  start_us_ = now_monotonic_us();
  next_deadline_us_ = start_us_;
  lifecycle_ = Lifecycle::inactive;
  return HalStatus::ok;
}

void SocketCanHal::send_rpdos(Cia402Goal goal) {
  for (int j = 0; j < config_.joint_count; ++j) {
    Drive& d = drives_[j];
    const canopen::Cia402Step step = canopen::master_step(d.diag.state, goal, d.fault_reset, d.diag.controlword);
    d.diag.controlword = step.controlword;
    canopen::DriveCommand c;
    c.x6040_controlword = step.controlword;
    c.x607a_target_position = d.target;
    send(d.bus, canopen::encode_rpdo1(d.node, c));
  }
}

HalStatus SocketCanHal::run_state_machine(Cia402Goal goal, std::uint32_t timeout_us) {
  const Cia402State wanted = goal == Cia402Goal::operation_enabled ? Cia402State::operation_enabled
                             : goal == Cia402Goal::switched_on     ? Cia402State::switched_on
                                                                   : Cia402State::switch_on_disabled;
  std::uint64_t t = now_monotonic_us();
  const std::uint64_t deadline = t + timeout_us;
  while (t < deadline) {
    bool done = true;
    for (int j = 0; j < config_.joint_count; ++j) done = done && drives_[j].diag.state == wanted;
    if (done) return HalStatus::ok;
    send_rpdos(goal);
    send_sync();
    sleep_until_us(next_grid_point(t, now_monotonic_us(), config_.period_us));
    t = now_monotonic_us();
    drain();
  }
  return HalStatus::timeout;
}

HalStatus SocketCanHal::activate() {
  if (lifecycle_ != Lifecycle::inactive) return HalStatus::wrong_state;
  // Seed every target from the actual position before enabling: no jump at transition 4.
  for (int j = 0; j < config_.joint_count; ++j) drives_[j].target = drives_[j].actual;
  const HalStatus s = run_state_machine(Cia402Goal::operation_enabled, config_.enable_timeout_us);
  if (s != HalStatus::ok) {
    static char message[160];
    int j = 0;
    while (j + 1 < config_.joint_count && drives_[j].diag.state == Cia402State::operation_enabled) ++j;
    std::snprintf(message, sizeof message,
                  "a drive did not reach operation enabled (node %u: %s, statusword 0x%04x, controlword 0x%04x, "
                  "%u TPDOs)",
                  drives_[j].node, canopen::name(drives_[j].diag.state), drives_[j].diag.statusword,
                  drives_[j].diag.controlword, drives_[j].diag.tpdo_received);
    last_error_ = message;
    return s;
  }
  holding_ = false;
  fault_ = RobotFault::none;
  next_deadline_us_ = now_monotonic_us();
  lifecycle_ = Lifecycle::active;
  return HalStatus::ok;
}

HalStatus SocketCanHal::deactivate() {
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  // Controlled stop: hold the last targets, then disable operation (5): drives switched on.
  lifecycle_ = Lifecycle::inactive;
  const HalStatus s = run_state_machine(Cia402Goal::switched_on, 200000);
  return s == HalStatus::ok ? HalStatus::ok : HalStatus::timeout;
}

HalStatus SocketCanHal::clear_fault() {
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  // A drive that is still silent cannot be resumed.
  for (int j = 0; j < config_.joint_count; ++j)
    if (!heartbeat_.heard(drives_[j].node)) return HalStatus::device_fault;
  for (int j = 0; j < config_.joint_count; ++j) {
    drives_[j].fault_reset = drives_[j].diag.state == Cia402State::fault;
    drives_[j].target = drives_[j].actual;
  }
  fault_ = RobotFault::none;
  fault_node_ = 0;
  holding_ = false;
  return HalStatus::ok;
}

ShutdownDrain SocketCanHal::shutdown(std::uint32_t limit_us) {
  for (int b = 0; b < config_.bus_count; ++b)
    if (sockets_[b].is_open()) send(b, canopen::encode_nmt(canopen::NmtCommand::stop, 0));
  flush();
  // A drive handles its bus's frames in order: it answers every SYNC sent before the NMT
  // stop, then reports "stopped" in its next heartbeat, sent on the same bus after those
  // TPDOs. Draining until every drive still heard reports stopped therefore counts every
  // TPDO of a drive that is behind (descheduled under load), instead of calling it lost
  // (docs/can.md "Frame accounting"). A drive that is lost is not waited for.
  ShutdownDrain result;
  const std::uint64_t start = now_monotonic_us();
  while (now_monotonic_us() - start < limit_us) {
    sleep_until_us(now_monotonic_us() + 5000);
    drain();
    if (heartbeat_.all_alive_in(canopen::NmtState::stopped)) {
      result.drives_stopped = true;
      break;
    }
  }
  result.waited_us = now_monotonic_us() - start;
  return result;
}

HalStatus SocketCanHal::wait_next_tick(std::uint64_t& now_us) {
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  // SYNC closes the cycle: the drives apply the RPDOs of this tick and answer with TPDO1
  // while we sleep. write() sends it right after the RPDOs (one system call per bus);
  // without a write() (inactive) it goes here.
  if (!synced_this_tick_) send_sync();
  synced_this_tick_ = false;
  // Ticks start on a grid of periods (docs/can.md "Tick schedule"). A tick less than a
  // period late runs at once and the grid is kept. One that would start a whole period
  // late is skipped with the periods missed, and the loop sleeps to the next grid point:
  // started at once instead, ticks that keep overrunning run back to back at the loop's
  // priority and never give the CPU away, and everything below it on that CPU starves.
  const std::uint64_t period = config_.period_us;
  HalStatus status = HalStatus::ok;
  next_deadline_us_ += period;
  const std::uint64_t before = now_monotonic_us();
  if (before >= next_deadline_us_ + period) {
    next_deadline_us_ = next_grid_point(next_deadline_us_, before, period);
    ++missed_deadlines_;
    status = HalStatus::deadline_missed;
  }
  sleep_until_us(next_deadline_us_);
  const std::uint64_t woke = now_monotonic_us();
  if (woke > next_deadline_us_ + config_.late_threshold_us) ++late_ticks_;
  if (woke > next_deadline_us_ + period) {
    // Woken a whole period late (descheduled while asleep): this tick runs now, on the
    // last grid point passed; no burst of SYNCs to catch up.
    ++missed_deadlines_;
    next_deadline_us_ += ((woke - next_deadline_us_) / period) * period;
    status = HalStatus::deadline_missed;
  }
  now_us = woke - start_us_;
  return status;
}

HalStatus SocketCanHal::read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) {
  (void)dt_us;
  if (lifecycle_ == Lifecycle::unconfigured) return HalStatus::wrong_state;
  drain();
  // Timeouts judged on a clock read after the drain, never before a frame's stamp.
  const canopen::HeartbeatEvent lost = heartbeat_.process(now_monotonic_us());
  if (lost.kind == canopen::HeartbeatEventKind::lost) raise(RobotFault::heartbeat_lost, lost.node_id);
  out.stamp_us = now_us;
  out.joint_count = config_.joint_count;
  out.joint_valid_mask = 0;
  for (int j = 0; j < config_.joint_count; ++j) {
    Drive& d = drives_[j];
    if (d.fresh) {
      out.joint_valid_mask |= 1u << j;
    } else {
      ++d.diag.tpdo_missing_ticks;
      if (d.ever && heartbeat_.heard(d.node)) out.joint_valid_mask |= 1u << j;  // late, not lost: last value
    }
    d.fresh = false;
    out.q[j] = canopen::counts_to_radians(d.actual);
    const double dt = static_cast<double>(d.actual_stamp_us - d.previous_stamp_us) * 1e-6;
    out.dq[j] = dt > 0.0 ? canopen::counts_to_radians(d.actual - d.previous_actual) / dt : 0.0;
    out.tau[j] = static_cast<double>(d.torque) * 1e-3 * config_.rated_torque_Nm[j];
  }
  // The sensor nodes (docs/can.md "Sensor nodes"): the last complete sample; before the
  // first one, or without the node, a zero wrench and an upright IMU at rest.
  for (int k = 0; k < kSensorNodes; ++k) {
    SensorNode& s = sensors_[k];
    if (!s.fresh && s.ever) ++s.diag.missing_ticks;
    s.fresh = false;
  }
  for (int foot = 0; foot < 2; ++foot) {
    const canopen::WrenchSample& w = sensors_[foot].wrench_latest;
    out.foot_wrench[foot] = sensors_[foot].ever ? Wrench{{w.force[0], w.force[1], w.force[2]},
                                                          {w.torque[0], w.torque[1], w.torque[2]}}
                                                : Wrench{};
  }
  if (sensors_[2].ever) {
    const canopen::ImuSample& m = sensors_[2].imu_latest;
    out.imu = ImuReading{{m.orientation_wxyz[0], m.orientation_wxyz[1], m.orientation_wxyz[2], m.orientation_wxyz[3]},
                         {m.angular_velocity[0], m.angular_velocity[1], m.angular_velocity[2]},
                         {m.linear_acceleration[0], m.linear_acceleration[1], m.linear_acceleration[2]}};
  } else {
    out.imu = ImuReading{{1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 9.81}};
  }
  return fault_ == RobotFault::none ? HalStatus::ok : HalStatus::device_fault;
}

HalStatus SocketCanHal::write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) {
  (void)now_us;
  (void)dt_us;
  if (lifecycle_ != Lifecycle::active) return HalStatus::wrong_state;
  if (command.joint_count != config_.joint_count) return HalStatus::invalid_command;
  std::int32_t counts[kMaxJoints];
  for (int j = 0; j < config_.joint_count; ++j)
    if (canopen::radians_to_counts(command.q_ref[j], counts[j]) != FrameStatus::ok) return HalStatus::invalid_command;
  if (command.enable && !holding_)
    for (int j = 0; j < config_.joint_count; ++j) drives_[j].target = counts[j];
  // Controlled stop (disabled command or a fault): every joint holds its last target.
  send_rpdos(Cia402Goal::operation_enabled);
  send_sync();
  synced_this_tick_ = true;
  for (int j = 0; j < config_.joint_count; ++j)
    if (drives_[j].diag.state == Cia402State::switch_on_disabled) drives_[j].fault_reset = false;
  return HalStatus::ok;
}

bool SocketCanHal::poll_goal(Goal& out) {
  (void)out;
  return false;
}

BusCounters SocketCanHal::bus_counters(int bus) const {
  BusCounters c = bits_[bus];
  c.tx_frames = sockets_[bus].tx_frames();
  c.tx_dropped = sockets_[bus].tx_dropped();
  c.rx_frames = sockets_[bus].rx_frames();
  c.rx_overflow = sockets_[bus].rx_overflow();
  return c;
}

std::uint64_t SocketCanHal::tpdo_received_total() const {
  std::uint64_t n = 0;
  for (int j = 0; j < config_.joint_count; ++j) n += drives_[j].diag.tpdo_received;
  return n;
}

}  // namespace walkreach::hal
