// Zero heap allocations in table binding, planning, re-planning and synthesis.
#include <gtest/gtest.h>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/synthesis.hpp"
#include "tests/primitives/synthetic_table.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::primitives {
namespace {

std::uint8_t g_image[capacity::kMaxTableBytes];
PrimitiveModel g_model;
SynthesisData g_data;
planner::PlannerModel g_planner;
planner::Plan g_plan;

TEST(PrimitivesAlloc, no_heap_in_load_plan_replan_and_ticks) {
  const std::size_t size = testing::make_synthetic_table(g_image, sizeof g_image);
  ASSERT_GT(size, 0u);
  tables::TableView view;
  walkreach::linux_support::HeapCounter::begin();
  PrimitiveStatus s = load_primitive_table(g_image, size, testing::kSynthModelHash, view, g_model);
  planner::PlannerStatus ps = primitives::load_planner_model(g_model, g_planner);
  for (int rep = 0; rep < 5 && s == PrimitiveStatus::ok && ps == planner::PlannerStatus::ok; ++rep) {
    ps = planner::plan_goal(g_planner, {2.0 + 0.3 * rep, 0.2}, g_plan);
    if (ps == planner::PlannerStatus::ok) s = start_plan(g_model, g_plan, g_data);
    int k = 0;
    while (s == PrimitiveStatus::ok && ps == planner::PlannerStatus::ok && !finished(g_data)) {
      if (k++ == 300) {
        ps = planner::replan(g_planner, {3.0 + 0.2 * rep, 0.15}, g_data.tick, g_plan);
        if (ps == planner::PlannerStatus::ok) s = update_plan(g_model, g_plan, g_data);
      }
      if (s == PrimitiveStatus::ok) s = synthesize_tick(g_model, g_data);
    }
  }
  const std::uint64_t allocations = walkreach::linux_support::HeapCounter::end();
  EXPECT_EQ(s, PrimitiveStatus::ok);
  EXPECT_EQ(ps, planner::PlannerStatus::ok);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach::primitives
