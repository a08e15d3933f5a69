// Benchmarks of the dynamic filter (docs/filter.md "Cost"):
//   DynamicFilterTick/walkreach                the default filter (full body, 0.7 s window,
//                                              5 ms grid, sliding window: one new sample of
//                                              3 IK solves + 1 RNEA per tick, preview servo)
//   DynamicFilterTick/walkreach_recompute_35ms the window re-evaluated every tick on
//                                              jrl-walkgen's 35 ms grid (21 samples)
// on the HRP-2 model walking at 0.2 m/s with the arms and chest moving (1600 ticks, 8 s).
// Only the filter's tick is timed (manual time; the WPG tick runs outside the timing).
// The sequence is deterministic and run 5 times; per tick the fastest run is kept, which
// removes preemption on this shared 2-core machine; the counters give the median, p99
// and maximum of those in microseconds (max_raw_us: the slowest single run;
// max_full_window_us: the maximum over the ticks with the window full, one new sample at
// most; first_tick_us: the first tick; the first 28 ticks fill the window, 5 samples each). Published anchor: the paper's WPG + DF
// 4 ms per 5 ms tick (Sec. 4, Xeon E3-1241 v3); no peer implementation installs here.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "tests/filter/filter_fixture.hpp"

namespace {

using namespace walkreach;
using namespace walkreach::filter;
using Clock = std::chrono::steady_clock;

void run(benchmark::State& state, const FilterConfig& config) {
  const test::Robot& r = test::hrp2();
  static wpg::WpgModel wm;
  static wpg::WpgData wd;
  static FilterModel fm;
  static FilterData fd;
  static test::UpperMotion um;
  um.robot = &r;
  um.swing = 0.2;
  FilterInput in;
  in.wpg_model = &wm;
  in.wpg_data = &wd;
  in.upper = UpperBodySource{test::upper_sample, &um};
  if (wpg::init_model(test::wpg_config(r), wm) != Status::ok || init_model(config, *r.model, *r.ik, fm) != FilterStatus::ok) {
    state.SkipWithError("configuration refused");
    return;
  }
  constexpr int kTicks = 1600;
  std::vector<double> best(kTicks, 1e30);
  std::vector<int> evaluated(kTicks, 0);
  double raw_max = 0.0, first = 0.0, samples = 0.0;
  int k = kTicks, not_ok = 0;
  wpg::WpgOutput wo;
  FilterOutput out;
  for (auto _ : state) {
    if (k == kTicks) {
      if (wpg::init(wm, wd, r.left, r.right) != Status::ok || init(fm, fd) != FilterStatus::ok) {
        state.SkipWithError("init refused");
        break;
      }
      wpg::request_start(wd);
      k = 0;
    }
    benchmark::DoNotOptimize(wpg::tick(wm, wd, wpg::WpgInput{0.2, 0.0, 0.0}, wo));
    um.now = wd.time;
    const auto t0 = Clock::now();
    const FilterStatus st = tick(fm, fd, in, out);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(out);
    not_ok += st != FilterStatus::ok;
    samples += out.samples_evaluated;
    evaluated[k] = out.samples_evaluated;
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    if (k == 0) {
      first = 1e6 * s;
    } else {
      best[k] = std::min(best[k], 1e6 * s);
      raw_max = std::max(raw_max, 1e6 * s);
    }
    ++k;
  }
  // Ticks that evaluate at most one new sample (the window full): their maximum apart from
  // the ticks that fill the window after init (1 + fill_per_tick samples each).
  double steady_max = 0.0;
  for (int i = 1; i < kTicks; ++i) {
    if (evaluated[i] <= 1) steady_max = std::max(steady_max, best[i]);
  }
  best.erase(best.begin());  // the first tick: reported apart
  std::sort(best.begin(), best.end());
  state.counters["median_us"] = best[best.size() / 2];
  state.counters["p99_us"] = best[static_cast<std::size_t>(0.99 * (best.size() - 1))];
  state.counters["max_us"] = best.back();
  state.counters["max_raw_us"] = raw_max;
  state.counters["first_tick_us"] = first;
  if (config.reuse) state.counters["max_full_window_us"] = steady_max;
  state.counters["samples_per_tick"] = samples / static_cast<double>(state.iterations());
  state.counters["not_ok"] = not_ok;
}

void DynamicFilterTick(benchmark::State& state) {
  run(state, test::filter_config(test::hrp2(), FilterMode::full));
}

void DynamicFilterTickRecompute35ms(benchmark::State& state) {
  FilterConfig c = test::filter_config(test::hrp2(), FilterMode::full);
  c.sampling_ticks = 7;
  c.reuse = false;
  run(state, c);
}

}  // namespace

BENCHMARK(DynamicFilterTick)->Name("DynamicFilterTick/walkreach")->UseManualTime()->Iterations(5 * 1600);
BENCHMARK(DynamicFilterTickRecompute35ms)
    ->Name("DynamicFilterTick/walkreach_recompute_35ms")
    ->UseManualTime()
    ->Iterations(5 * 1600);

BENCHMARK_MAIN();
