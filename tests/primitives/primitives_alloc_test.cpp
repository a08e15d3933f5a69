// Zero heap allocations in synthesis, planning and re-planning (issue 6 budget).
#include <gtest/gtest.h>

#include "firmware/primitives/synthesis.hpp"
#include "tests/primitives/synthetic_table.hpp"
#include "tests/unit/alloc_heap_counter.hpp"

namespace walkreach::primitives {
namespace {

std::uint8_t g_image[capacity::kMaxTableBytes];
PrimitiveModel g_model;
SynthesisData g_data;

TEST(PrimitivesAlloc, no_heap_in_load_plan_replan_and_ticks) {
  const std::size_t size = testing::make_synthetic_table(g_image, sizeof g_image);
  ASSERT_GT(size, 0u);
  tables::TableView view;
  walkreach::testing::HeapCounter::begin();
  PrimitiveStatus s = load_primitive_table(g_image, size, testing::kSynthModelHash, view, g_model);
  for (int rep = 0; rep < 5 && s == PrimitiveStatus::ok; ++rep) {
    s = plan_goal(g_model, {2.0 + 0.3 * rep, 0.2}, g_data);
    int k = 0;
    while (s == PrimitiveStatus::ok && !finished(g_data)) {
      if (k++ == 300) s = replan_goal(g_model, {3.0 + 0.2 * rep, 0.15}, g_data);
      if (s == PrimitiveStatus::ok) s = synthesize_tick(g_model, g_data);
    }
  }
  const std::uint64_t allocations = walkreach::testing::HeapCounter::end();
  EXPECT_EQ(s, PrimitiveStatus::ok);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach::primitives
