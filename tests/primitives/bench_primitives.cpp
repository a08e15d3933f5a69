// bench_primitives: PlanWhole/walkreach (plan + a whole 1280-tick trajectory; budget 1 ms,
// the paper: 81-86 ms on a 3.5 GHz Xeon) and SynthTick/walkreach (one 5 ms tick; 2 us).
// The table is the synthetic 4+3 table (same sizes as a trained 4+3 upper-body table).
#include <benchmark/benchmark.h>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "tests/primitives/synthetic_table.hpp"

namespace walkreach::primitives {
namespace {

std::uint8_t g_image[capacity::kMaxTableBytes];
PrimitiveModel g_model;
SynthesisData g_data;
tables::TableView g_view;
planner::PlannerModel g_planner;
planner::Plan g_plan;

bool setup() {
  const std::size_t size = testing::make_synthetic_table(g_image, sizeof g_image);
  return load_primitive_table(g_image, size, testing::kSynthModelHash, g_view, g_model) == PrimitiveStatus::ok &&
         primitives::load_planner_model(g_model, g_planner) == planner::PlannerStatus::ok;
}

// Step planner and LWLR of a fresh approach to `goal` (what a goal frame triggers).
bool start_approach(const planner::PlanGoal& goal) {
  return planner::plan_goal(g_planner, goal, g_plan) == planner::PlannerStatus::ok &&
         start_plan(g_model, g_plan, g_data) == PrimitiveStatus::ok;
}

void PlanWhole(benchmark::State& state) {
  if (!setup()) state.SkipWithError("table");
  for (auto _ : state) {
    // 1280 ticks: re-plan the goal as far as needed and run the ticks
    if (!start_approach({2.4, 0.2})) {
      state.SkipWithError("plan");
      break;
    }
    int ticks = 0;
    while (ticks < 1280) {
      // the goal was planned once above: the same goal plans again
      if (finished(g_data)) benchmark::DoNotOptimize(start_approach({2.4, 0.2}));
      benchmark::DoNotOptimize(synthesize_tick(g_model, g_data));
      ++ticks;
    }
    benchmark::DoNotOptimize(g_data.q[0]);
  }
}
BENCHMARK(PlanWhole)->Name("PlanWhole/walkreach")->Unit(benchmark::kMicrosecond);

void SynthTick(benchmark::State& state) {
  if (!setup()) state.SkipWithError("table");
  if (!start_approach({3.9, 0.2})) state.SkipWithError("plan");
  for (auto _ : state) {
    if (finished(g_data)) benchmark::DoNotOptimize(start_approach({3.9, 0.2}));  // planned once above
    benchmark::DoNotOptimize(synthesize_tick(g_model, g_data));
    benchmark::DoNotOptimize(g_data.q[0]);
  }
}
BENCHMARK(SynthTick)->Name("SynthTick/walkreach")->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace walkreach::primitives

BENCHMARK_MAIN();
