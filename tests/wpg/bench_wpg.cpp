// Benchmarks of the walking pattern generator (issue 4 budgets, DESIGN.md):
//   QpSolve/walkreach      warm-started solve of the WPG QPs of a closed-loop walking
//                          sequence (the previous tick's active set): median, max
//   QpSolveCold/walkreach  the same QPs from an empty active set
//   WpgTick/walkreach      whole tick (QP build + solve + state/swing update)
// Each solve / tick is timed on its own (manual time). Every QP (tick) of the sequence is
// run several times; per QP the fastest run is kept, which removes preemption by other
// processes on this shared 2-core machine, and the counters give the median and the
// maximum of those over the sequence in microseconds (max_raw_us: the slowest single run,
// preemption included). The QPs are recorded once by running the
// WPG with jrl-walkgen weights (alpha 1, beta 1e-6, gamma 1e-5). No reference QP solver
// for C/C++ is packaged by Debian 12 (no eiquadprog, quadprog, qpOASES, OSQP; only
// r-cran-quadprog), so none runs in the same binary.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "firmware/wpg/wpg.hpp"

namespace {

using namespace walkreach;
using namespace walkreach::wpg;
using Clock = std::chrono::steady_clock;

WpgInput reference(double t) {
  if (t < 3.0) return {0.3, 0.0, 0.0};
  if (t < 5.0) return {0.5, 0.0, 0.0};
  if (t < 7.0) return {0.2, 0.0, 0.3};
  if (t < 9.0) return {0.0, 0.1, 0.0};
  return {0.4, 0.0, -0.2};
}

struct Recorded {
  WpgQpSolver::LeastDistance problem;
  std::vector<int> warm;
};

const WpgModel& model() {
  static WpgModel m;
  static bool done = false;
  if (!done) {
    init_model(WpgConfig{}, m);
    done = true;
  }
  return m;
}

// A closed-loop walking sequence of 2200 ticks (11 s); every 4th QP recorded (550).
const std::vector<std::unique_ptr<Recorded>>& recorded() {
  static std::vector<std::unique_ptr<Recorded>> qps;
  if (!qps.empty()) return qps;
  static WpgData d;
  init(model(), d);
  request_start(d);
  WpgOutput o;
  for (int k = 0; k < 2200; ++k) {
    tick(model(), d, reference(k * 0.005), o);
    if (k % 4 == 0 && o.qp_status == qp::QpStatus::ok) {
      auto r = std::make_unique<Recorded>();
      r->problem = d.solver.least_distance();
      r->warm.assign(d.warm_rows, d.warm_rows + d.warm_count);
      qps.push_back(std::move(r));
    }
  }
  return qps;
}

void report(benchmark::State& state, std::vector<double> best, double raw_max) {
  std::sort(best.begin(), best.end());
  state.counters["median_us"] = best[best.size() / 2];
  state.counters["p99_us"] = best[static_cast<size_t>(0.99 * (best.size() - 1))];
  state.counters["max_us"] = best.back();
  state.counters["max_raw_us"] = raw_max;
}

void solve_sequence(benchmark::State& state, bool warm) {
  const auto& qps = recorded();
  static WpgQpSolver solver;
  std::vector<double> best(qps.size(), 1e30);
  double raw_max = 0.0;
  int iterations_max = 0;
  size_t i = 0;
  for (auto _ : state) {
    const Recorded& r = *qps[i % qps.size()];
    solver.least_distance() = r.problem;
    if (warm) solver.set_active_set(r.warm.data(), static_cast<int>(r.warm.size()));
    const auto t0 = Clock::now();
    const qp::QpStatus st = solver.solve_least_distance(warm);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(st);
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[i % qps.size()] = std::min(best[i % qps.size()], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    iterations_max = std::max(iterations_max, solver.iterations());
    ++i;
  }
  report(state, best, raw_max);
  state.counters["qp_iterations_max"] = iterations_max;
  state.counters["qps"] = static_cast<double>(qps.size());
}

void QpSolve(benchmark::State& state) { solve_sequence(state, true); }
void QpSolveCold(benchmark::State& state) { solve_sequence(state, false); }

void WpgTick(benchmark::State& state) {
  static WpgData d;
  constexpr int kTicks = 2200;
  std::vector<double> best(kTicks, 1e30);
  double raw_max = 0.0;
  int k = 0;
  init(model(), d);
  request_start(d);
  WpgOutput o;
  for (auto _ : state) {
    if (k == kTicks) {
      init(model(), d);
      request_start(d);
      k = 0;
    }
    const WpgInput in = reference(k * 0.005);
    const auto t0 = Clock::now();
    const WpgStatus st = tick(model(), d, in, o);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(st);
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    best[k] = std::min(best[k], 1e6 * s);
    raw_max = std::max(raw_max, 1e6 * s);
    ++k;
  }
  report(state, best, raw_max);
}

}  // namespace

BENCHMARK(QpSolve)->Name("QpSolve/walkreach")->UseManualTime()->Iterations(5 * 550);
BENCHMARK(QpSolveCold)->Name("QpSolveCold/walkreach")->UseManualTime()->Iterations(5 * 550);
BENCHMARK(WpgTick)->Name("WpgTick/walkreach")->UseManualTime()->Iterations(5 * 2200);

BENCHMARK_MAIN();
