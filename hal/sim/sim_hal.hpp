// In-process simulation backend of the HAL (docs/sim.md): the firmware's tick loop
// runs unchanged against sim::Simulation (the ODE model of HRP-2). Lockstep: every
// wait_next_tick() advances the simulation by one control period (period / physics_dt
// physics steps); the tick time is simulation time, so a run is independent of the host's
// speed and two runs with the same inputs are bit-identical (docs/sim.md).
//
// Lifecycle (hal/hal.hpp): unconfigured -> configure() -> inactive (sensors readable, the
// servos hold the initial posture) -> activate() -> active (targets from write() apply)
// -> deactivate() -> inactive (servos hold where they are). A fall with stop_on_fall ends
// the run: wait_next_tick() returns stopped from then on.
#pragma once

#include <cstdint>

#include "hal/goal_queue.hpp"
#include "hal/hal.hpp"
#include "sim/simulation.hpp"

namespace walkreach::hal {

class SimHal final : public HardwareInterface {
 public:
  // Called after every physics step (for logging and references at the physics rate).
  class StepObserver {
   public:
    virtual ~StepObserver() = default;
    virtual void on_physics_step(const sim::Simulation& sim) = 0;
  };

  explicit SimHal(sim::Simulation& sim, std::uint32_t period_us = capacity::kControlPeriodUs);

  HalStatus configure() override;
  HalStatus activate() override;
  HalStatus deactivate() override;
  Lifecycle lifecycle() const override { return lifecycle_; }
  HalStatus wait_next_tick(std::uint64_t& now_us) override;
  HalStatus read(std::uint64_t now_us, std::uint32_t dt_us, SensorFrame& out) override;
  HalStatus write(std::uint64_t now_us, std::uint32_t dt_us, const JointCommand& command) override;
  [[nodiscard]] bool poll_goal(Goal& out) override;
  int joint_count() const override { return sim_.joint_count(); }
  const char* backend_name() const override { return "sim"; }

  // Script hooks: goals (the scene's goal, or any) and a physics-step observer.
  [[nodiscard]] bool push_goal(const Goal& goal);  // false when the 8-entry queue is full
  void set_observer(StepObserver* observer) { observer_ = observer; }
  sim::Simulation& simulation() { return sim_; }
  std::uint32_t period_us() const { return period_us_; }
  int steps_per_tick() const { return steps_per_tick_; }

 private:
  sim::Simulation& sim_;
  std::uint32_t period_us_;
  int steps_per_tick_ = 0;
  Lifecycle lifecycle_ = Lifecycle::unconfigured;
  std::uint64_t ticks_ = 0;
  StepObserver* observer_ = nullptr;
  double q_buffer_[kMaxJoints] = {};
  GoalQueue goals_;
};

}  // namespace walkreach::hal
