// SocketCAN backend: CiA 402 drives in cyclic synchronous position mode, one node per
// joint, split over up to four drive buses (docs/can.md "Bus split").
//
// Per tick:   wait_next_tick: SYNC on every bus (the RPDOs written last tick apply now),
//             sleep to the deadline on the period grid (a tick a whole period late is
//             skipped: the loop always sleeps)  ->  read: drain TPDO1/EMCY/heartbeats,
//             heartbeat supervision, drive states  ->  write: state-machine controlword +
//             target position in RPDO1 per drive.
// Start-up (configure): NMT reset communication, wait for every boot-up / heartbeat, SDO
// 0x6060 = 8 (CSP) and 0x1017 heartbeat time, NMT start, SYNC until every drive reported
// its position.  activate: targets seeded from the actual positions, then the CiA 402
// sequence 2, 3, 4 per drive.  A silent drive (heartbeat lost), an EMCY, a drive in fault
// or a drive leaving operational makes read() return device_fault: the app stops the
// controller and write() holds every joint at its last target (controlled stop).
// Sockets are non-blocking; nothing here allocates.
#pragma once

#include <cstdint>

#include "firmware/canopen/cia402.hpp"
#include "firmware/canopen/sensor_pdo.hpp"
#include "firmware/canopen/drive_pdo.hpp"
#include "firmware/canopen/nmt.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/common/capacity.hpp"
#include "hal/hal.hpp"
#include "hal/socketcan/can_socket.hpp"

namespace walkreach::hal {

inline constexpr int kMaxCanBuses = capacity::kMaxCanBuses;

struct SocketCanConfig {
  int bus_count = 4;
  const char* bus_names[kMaxCanBuses] = {"can0", "can1", "can2", "can3"};
  int joint_count = 30;
  std::uint8_t joint_bus[kMaxJoints] = {};   // bus index of each joint's drive
  std::uint8_t joint_node[kMaxJoints] = {};  // CANopen node id of each joint's drive
  double rated_torque_Nm[kMaxJoints] = {};   // 0x6076; 0 means 300 N m
  std::uint32_t period_us = capacity::kControlPeriodUs;
  std::uint16_t heartbeat_producer_ms = 100;       // written to each drive's 0x1017
  std::uint32_t heartbeat_consumer_us = 400000;    // 4 producer periods: tolerates late ticks
  std::uint32_t boot_timeout_us = 10000000;       // generous: qemu-aarch64 in UML starts slowly
  std::uint32_t enable_timeout_us = 5000000;
  std::uint32_t late_threshold_us = 1000;          // a wake this late counts as a late tick
  bool configure_drives_by_sdo = true;             // 0x6060 and 0x1017 at configure()
  // The sensor nodes (docs/can.md "Sensor nodes"): [0] right ankle F/T, [1] left ankle
  // F/T, [2] trunk IMU; their bus index and node id. sensor_node 0: not on the bus (the
  // reading is then zero wrench, identity IMU).
  std::uint8_t sensor_bus[3] = {};
  std::uint8_t sensor_node[3] = {};
};

// HRP-2 default: bus 0 RLEG + CHEST, bus 1 LLEG + HEAD, bus 2 RARM, bus 3 LARM; node id =
// joint index + 1 (model joint order, firmware/model/hrp2_robot.hpp). Sensor nodes: right
// F/T and IMU on bus 0, left F/T on bus 1 (firmware/canopen/sensor_pdo.hpp).
void hrp2_default_bus_map(SocketCanConfig& config);

inline constexpr int kSensorNodes = 3;  // right F/T, left F/T, IMU

struct SensorDiagnostics {
  std::uint32_t samples = 0;         // complete samples received
  std::uint32_t frames = 0;          // frames decoded
  std::uint32_t missing_ticks = 0;   // reads with no fresh complete sample (after the first)
  std::uint32_t malformed = 0;       // frames of the node refused by the decoder
};

struct DriveDiagnostics {
  canopen::Cia402State state = canopen::Cia402State::unknown;
  std::uint16_t statusword = 0;
  std::uint16_t controlword = 0;
  std::uint16_t last_emcy = 0;
  std::uint32_t tpdo_received = 0;
  std::uint32_t tpdo_missing_ticks = 0;  // reads with no fresh TPDO from this drive
};

// How shutdown() ended: every drive still heard reported stopped, after waited_us.
struct ShutdownDrain {
  bool drives_stopped = false;
  std::uint64_t waited_us = 0;
};

struct BusCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;
  std::uint64_t rx_frames = 0;
  std::uint32_t rx_overflow = 0;
  std::uint64_t tx_bits = 0;  // exact stuffed length of every frame sent
  std::uint64_t rx_bits = 0;
};

class SocketCanHal final : public HardwareInterface {
 public:
  explicit SocketCanHal(const SocketCanConfig& config);

  HalStatus configure() override;
  HalStatus activate() override;
  HalStatus deactivate() override;
  Lifecycle lifecycle() const override { return lifecycle_; }
  HalStatus wait_next_tick(std::uint64_t& now_us) override;
  HalStatus read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) override;
  HalStatus write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) override;
  [[nodiscard]] bool poll_goal(Goal& out) override;  // goals come on the node bus (firmware/app): false
  int joint_count() const override { return config_.joint_count; }
  const char* backend_name() const override { return "socketcan"; }

  // Fault that caused device_fault (first one wins until clear_fault()).
  canopen::RobotFault fault() const { return fault_; }
  std::uint8_t fault_node() const { return fault_node_; }
  // Resume after a stop: fault reset (15) on faulted drives, targets re-seeded from the
  // actual positions. Only while active, and refused (device_fault) while a drive is silent.
  HalStatus clear_fault();
  // NMT stop to every drive, then drains the buses until every drive still heard has
  // reported NMT stopped (all its TPDOs are in), at most `limit_us`.
  ShutdownDrain shutdown(std::uint32_t limit_us = 10000000);

  std::uint32_t late_ticks() const { return late_ticks_; }
  std::uint32_t missed_deadlines() const { return missed_deadlines_; }
  std::uint64_t sync_count() const { return sync_count_; }
  const DriveDiagnostics& drive(int joint) const { return drives_[joint].diag; }
  const SensorDiagnostics& sensor(int k) const { return sensors_[k].diag; }
  BusCounters bus_counters(int bus) const;
  std::uint64_t tpdo_received_total() const;
  std::uint64_t rpdo_sent_total() const { return rpdo_sent_; }            // taken by the kernel
  std::uint64_t rpdo_send_dropped_total() const { return rpdo_send_dropped_; }  // kernel queue full
  const char* last_error() const { return last_error_; }

 private:
  struct Drive {
    std::uint8_t bus = 0;
    std::uint8_t node = 0;
    std::int32_t target = 0;        // [inc] sent in RPDO1
    std::int32_t actual = 0;        // [inc] last TPDO1
    std::int32_t previous_actual = 0;
    std::int16_t torque = 0;
    bool fresh = false;             // TPDO since the last read
    bool ever = false;              // any TPDO yet
    bool fault_reset = false;
    std::uint64_t actual_stamp_us = 0;
    std::uint64_t previous_stamp_us = 0;
    DriveDiagnostics diag;
  };

  struct SensorNode {
    canopen::WrenchSample wrench, wrench_latest;  // being assembled, last complete
    canopen::ImuSample imu, imu_latest;
    std::uint8_t parts = 0;  // frames of the sample being assembled (bit = TPDO n - 1)
    bool fresh = false, ever = false;
    SensorDiagnostics diag;
  };
  bool handle_sensor(int bus, const canopen::CanFrame& frame);  // true: a sensor node's frame

  std::uint64_t now_monotonic_us() const;
  void sleep_until_us(std::uint64_t t);
  void drain();  // every drive bus, bounded; frames stamped when received
  void handle(int bus, const canopen::CanFrame& frame, std::uint64_t now_us);
  void raise(canopen::RobotFault fault, std::uint8_t node);
  void send(int bus, const canopen::CanFrame& frame);  // queued; flush() sends
  void flush();
  void send_sync();  // queues SYNC on every bus and flushes
  void send_rpdos(canopen::Cia402Goal goal);
  int joint_of(int bus, std::uint8_t node) const;
  [[nodiscard]] bool sdo_write_all(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t bytes);
  HalStatus run_state_machine(canopen::Cia402Goal goal, std::uint32_t timeout_us);

  SocketCanConfig config_;
  Lifecycle lifecycle_ = Lifecycle::unconfigured;
  CanSocket sockets_[kMaxCanBuses];
  BusCounters bits_[kMaxCanBuses] = {};
  canopen::CanFrame tx_queue_[kMaxCanBuses][CanSocket::kBatch] = {};
  int tx_count_[kMaxCanBuses] = {};
  bool synced_this_tick_ = false;
  Drive drives_[kMaxJoints] = {};
  SensorNode sensors_[kSensorNodes] = {};
  std::int8_t joint_by_node_[kMaxCanBuses][128] = {};
  canopen::HeartbeatConsumer heartbeat_;
  canopen::RobotFault fault_ = canopen::RobotFault::none;
  std::uint8_t fault_node_ = 0;
  bool holding_ = false;  // controlled stop: targets frozen
  std::uint64_t next_deadline_us_ = 0;
  std::uint64_t start_us_ = 0;
  std::uint32_t late_ticks_ = 0;
  std::uint32_t missed_deadlines_ = 0;
  std::uint64_t sync_count_ = 0;
  std::uint64_t rpdo_sent_ = 0;
  std::uint64_t rpdo_send_dropped_ = 0;
  std::uint32_t sdo_pending_ = 0;  // bitmask of joints awaiting an SDO response
  bool sdo_failed_ = false;
  const char* last_error_ = "";
};

}  // namespace walkreach::hal
