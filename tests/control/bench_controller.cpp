// ControllerTick/walkreach: the whole tick of the walking controller (planner step,
// synthesis run-ahead, WPG, dynamic filter, IK, odometry) over a full drawer approach
// (docs/control.md). The robot is kinematic here (measured joints = the last targets,
// feet loaded as planned), so the figures are the controller's alone. Reports the median
// (Google Benchmark) and the p99 and max of single ticks as counters, in thread CPU time
// (cpu_*: immune to preemption on a loaded machine, where a 4 ms scheduler slice shows up
// in wall time) and wall time (wall_*).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <time.h>

#include "tests/control/walking_fixture.hpp"

namespace {

using namespace walkreach;
using namespace walkreach::control::test;

void ControllerTick(benchmark::State& state) {
  Fixture& f = fixture();
  start(f);
  std::vector<double> us, cpu;
  us.reserve(1 << 16);
  cpu.reserve(1 << 16);
  auto thread_cpu_us = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  };
  for (auto _ : state) {
    if (f.data.state == control::WalkState::standing && f.data.tick > 10) start(f);  // the next approach
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_us();
    benchmark::DoNotOptimize(step(f));
    cpu.push_back(thread_cpu_us() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());

  }
  for (auto* v : {&us, &cpu}) std::sort(v->begin(), v->end());
  if (!us.empty()) {
    state.counters["wall_median_us"] = us[us.size() / 2];
    state.counters["wall_p99_us"] = us[static_cast<std::size_t>(0.99 * (us.size() - 1))];
    state.counters["wall_max_us"] = us.back();
    state.counters["cpu_median_us"] = cpu[cpu.size() / 2];
    state.counters["cpu_p99_us"] = cpu[static_cast<std::size_t>(0.99 * (cpu.size() - 1))];
    state.counters["cpu_max_us"] = cpu.back();
  }
}
// One full approach: walk, reach, hold, return (about 3,800 ticks).
BENCHMARK(ControllerTick)->Name("ControllerTick/walkreach")->Iterations(3800)->Repetitions(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
