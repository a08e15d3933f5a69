// Zero heap allocations in binding the planner, planning and re-planning.
#include <gtest/gtest.h>

#include "firmware/planner/planner.hpp"
#include "firmware/primitives/primitive_model.hpp"
#include "tests/primitives/synthetic_table.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::planner {
namespace {

std::uint8_t g_image[capacity::kMaxTableBytes];
primitives::PrimitiveModel g_primitives;
PlannerModel g_model;
Plan g_plan;

TEST(PlannerAlloc, no_heap_in_bind_plan_and_replan) {
  const std::size_t size = primitives::testing::make_synthetic_table(g_image, sizeof g_image);
  ASSERT_GT(size, 0u);
  tables::TableView view;
  ASSERT_EQ(primitives::load_primitive_table(g_image, size, primitives::testing::kSynthModelHash, view, g_primitives),
            primitives::PrimitiveStatus::ok);
  walkreach::linux_support::HeapCounter::begin();
  PlannerStatus s = primitives::load_planner_model(g_primitives, g_model);
  int replans = 0;
  for (int rep = 0; rep < 20 && s == PlannerStatus::ok; ++rep) {
    const double D = 1.6 + 0.15 * rep;
    s = plan_goal(g_model, {D, 0.1 + 0.01 * rep}, g_plan);
    // re-plans during the first two steps, the goal moving farther each time
    for (std::uint32_t tick = 0; s == PlannerStatus::ok && tick < 2 * g_model.ticks_per_action; tick += 97, ++replans)
      s = replan(g_model, {D + 0.5 + 0.0005 * tick, 0.2}, tick, g_plan);
  }
  const std::uint64_t allocations = walkreach::linux_support::HeapCounter::end();
  EXPECT_EQ(s, PlannerStatus::ok);
  EXPECT_GT(replans, 100);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach::planner
