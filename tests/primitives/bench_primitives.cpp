// bench_primitives: PlanWhole/walkreach (plan + a whole 1280-tick trajectory; budget 1 ms,
// the paper: 81-86 ms on a 3.5 GHz Xeon) and SynthTick/walkreach (one 5 ms tick; 2 us).
// The table is the synthetic 4+3 table (same sizes as a trained 4+3 upper-body table).
#include <benchmark/benchmark.h>

#include "firmware/primitives/synthesis.hpp"
#include "tests/primitives/synthetic_table.hpp"

namespace walkreach::primitives {
namespace {

std::uint8_t g_image[capacity::kMaxTableBytes];
PrimitiveModel g_model;
SynthesisData g_data;
tables::TableView g_view;

bool setup() {
  const std::size_t size = testing::make_synthetic_table(g_image, sizeof g_image);
  return load_primitive_table(g_image, size, testing::kSynthModelHash, g_view, g_model) == PrimitiveStatus::ok;
}

void PlanWhole(benchmark::State& state) {
  if (!setup()) state.SkipWithError("table");
  for (auto _ : state) {
    // 1280 ticks: re-plan the goal as far as needed and run the ticks
    plan_goal(g_model, {2.4, 0.2}, g_data);
    int ticks = 0;
    while (ticks < 1280) {
      if (finished(g_data)) plan_goal(g_model, {2.4, 0.2}, g_data);
      synthesize_tick(g_model, g_data);
      ++ticks;
    }
    benchmark::DoNotOptimize(g_data.q[0]);
  }
}
BENCHMARK(PlanWhole)->Name("PlanWhole/walkreach")->Unit(benchmark::kMicrosecond);

void SynthTick(benchmark::State& state) {
  if (!setup()) state.SkipWithError("table");
  plan_goal(g_model, {3.9, 0.2}, g_data);
  for (auto _ : state) {
    if (finished(g_data)) plan_goal(g_model, {3.9, 0.2}, g_data);
    synthesize_tick(g_model, g_data);
    benchmark::DoNotOptimize(g_data.q[0]);
  }
}
BENCHMARK(SynthTick)->Name("SynthTick/walkreach")->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace walkreach::primitives

BENCHMARK_MAIN();
