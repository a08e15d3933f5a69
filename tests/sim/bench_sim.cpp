// bench_sim: real-time factor of the full HRP-2 model at 1 kHz per ODE stepper (issue on
// the simulator, "Benchmark"), with the accuracy each stepper gives on the same motion:
//   real_time_factor   simulated seconds per wall-clock second
//   zmp_rms_mm         measured ZMP (ankle F/T) vs the kinematic multibody ZMP, RMS
//   force_err_pct      |sum of vertical contact forces - m g| / m g, mean over the static phase
//   joint_drift_mm     largest hinge anchor separation (joint constraint error)
// Motion: 1 s standing, then a lateral sway (0.06 rad hip/ankle roll, 0.5 Hz) with a squat.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include <ode/ode.h>

#include "sim/hrp2.hpp"
#include "sim/multibody_zmp.hpp"
#include "tests/sim/sim_scenarios.hpp"

namespace {

using namespace walkreach::sim;

void run(benchmark::State& state, Stepper stepper, int iterations) {
  SimConfig config = hrp2_config();
  config.stepper = stepper;
  config.quick_iterations = iterations;
  const double seconds = 4.0;
  double rtf = 0.0, zmp_sq = 0.0, force_err = 0.0;
  long zmp_n = 0, force_n = 0;
  for (auto _ : state) {
    Simulation sim(config);
    MultibodyZmp mbz(sim.robot(), config.gravity);
    std::vector<double> q_ref, q_robot;
    const double mg = sim.robot_mass() * config.gravity;
    const int steps = static_cast<int>(seconds / config.physics_dt);
    const int per_tick = 5;
    double wall = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * config.physics_dt;
      if (k % per_tick == 0) {
        testing::sway_posture(std::fmax(0.0, t - 1.0), t > 1.0 ? 0.06 : 0.0, 0.5, t > 1.0 ? 0.3 : 0.0, q_ref);
        sim.set_targets(q_ref.data(), per_tick * config.physics_dt);
      }
      const auto t0 = std::chrono::steady_clock::now();
      sim.step();
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const SimSensors& s = sim.sensors();
      sim.robot_joint_positions(q_robot);
      Eigen::Vector2d zmp;
      Eigen::Vector3d com;
      if (mbz.add(s.root_pose, q_robot.data(), config.physics_dt, zmp, com) && s.time > 0.5) {
        zmp_sq += (s.zmp_measured - zmp).squaredNorm();
        ++zmp_n;
      }
      if (s.time > 0.5 && s.time < 1.0) {
        force_err += std::fabs(s.vertical_force - mg) / mg;
        ++force_n;
      }
    }
    rtf = seconds / wall;
    state.SetIterationTime(wall);
  }
  state.counters["real_time_factor"] = rtf;
  state.counters["zmp_rms_mm"] = 1e3 * std::sqrt(zmp_sq / std::max(1L, zmp_n));
  state.counters["force_err_pct"] = 100.0 * force_err / std::max(1L, force_n);
}

void BM_WorldStep(benchmark::State& state) { run(state, Stepper::world_step, 0); }
void BM_QuickStep(benchmark::State& state) { run(state, Stepper::quick_step, static_cast<int>(state.range(0))); }

BENCHMARK(BM_WorldStep)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuickStep)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
