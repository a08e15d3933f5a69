// bench_sim: real-time factor of the full HRP-2 model at 1 kHz per ODE stepper (docs/sim.md
// "Stepper choice and speed"), with the accuracy each stepper gives on the same motion:
//   real_time_factor      simulated s per wall-clock s of Simulation::step() (collision + step + sensors)
//   cpu_real_time_factor  the same per thread CPU s (insensitive to other load on the machine)
//   zmp_rms_mm            measured ZMP (ankle F/T) vs the firmware model's multibody ZMP, RMS
//   force_err_pct         |sum of vertical contact forces - m g| / m g, max over 0.5..1 s standing
//   cop_vs_ft_rms_mm      contact centre of pressure vs F/T ZMP (internal consistency)
// Motion: 1 s standing, then a lateral sway (0.06 rad hip/ankle roll, 0.5 Hz) with a squat.
// BM_WorldStep is the default model (compound joints: ball hips and universal pairs,
// docs/sim.md "Speed"), 5 repetitions (median reported); BM_WorldStepPairs the same with
// universal pairs only (exact), BM_WorldStepHinges with 30 separate hinges.
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>

#include "sim/hrp2.hpp"
#include "tests/sim/model_zmp.hpp"
#include "tests/sim/sim_scenarios.hpp"

namespace {

using namespace walkreach::sim;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void run(benchmark::State& state, Stepper stepper, int iterations, bool compound = true, bool balls = true) {
  SimConfig config = hrp2_config();
  config.compound_joints = compound;
  config.ball_joints = balls;
  config.stepper = stepper;
  config.quick_iterations = iterations;
  const double seconds = 4.0;
  double wall = 0.0, cpu = 0.0, zmp_sq = 0.0, cop_sq = 0.0, force_err = 0.0;
  long zmp_n = 0;
  bool fell = false;
  for (auto _ : state) {
    Simulation sim(config);
    testing::ModelZmp reference(config.urdf_path, sim);
    std::vector<double> q_ref;
    const double mg = sim.robot_mass() * config.gravity;
    const int steps = static_cast<int>(seconds / config.physics_dt);
    wall = cpu = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * config.physics_dt;
      if (k % 5 == 0) {
        testing::sway_posture(std::fmax(0.0, t - 1.0), t > 1.0 ? 0.06 : 0.0, 0.5, t > 1.0 ? 0.3 : 0.0, q_ref);
        sim.set_targets(q_ref.data(), 5 * config.physics_dt);
      }
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_s();
      if (!sim.step()) break;
      cpu += thread_cpu_s() - c0;
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      const SimSensors& s = sim.sensors();
      Eigen::Vector3d zmp;
      if (reference.after_step(s, config.physics_dt, zmp) && s.time > 0.5) {
        zmp_sq += (s.zmp_measured - zmp.head<2>()).squaredNorm();
        cop_sq += (s.zmp_measured - s.cop_contact).squaredNorm();
        ++zmp_n;
      }
      if (s.time > 0.5 && s.time < 1.0) force_err = std::max(force_err, std::fabs(s.vertical_force - mg) / mg);
    }
    fell = sim.sensors().fell;
    state.SetIterationTime(wall);
  }
  state.counters["real_time_factor"] = seconds / wall;
  state.counters["cpu_real_time_factor"] = seconds / cpu;
  state.counters["zmp_rms_mm"] = 1e3 * std::sqrt(zmp_sq / std::max(1L, zmp_n));
  state.counters["cop_vs_ft_rms_mm"] = 1e3 * std::sqrt(cop_sq / std::max(1L, zmp_n));
  state.counters["force_err_pct"] = 100.0 * force_err;
  state.counters["fell"] = fell ? 1.0 : 0.0;
}

// the default model (compound joints) and the model with 30 separate hinges
void BM_WorldStep(benchmark::State& state) { run(state, Stepper::world_step, 0); }
void BM_WorldStepPairs(benchmark::State& state) { run(state, Stepper::world_step, 0, true, false); }
void BM_WorldStepHinges(benchmark::State& state) { run(state, Stepper::world_step, 0, false); }
void BM_QuickStep(benchmark::State& state) { run(state, Stepper::quick_step, static_cast<int>(state.range(0))); }

BENCHMARK(BM_WorldStep)->UseManualTime()->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorldStepPairs)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorldStepHinges)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuickStep)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
