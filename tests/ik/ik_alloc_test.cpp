// Zero heap allocations in init_model() and solve() (docs/ik.md "Tests"), counted by
// interposing malloc / operator new over 10,000 solves: hand tasks on and off, postures,
// velocity limits, unreachable and invalid targets. The HRP-2 model and the targets are
// built before counting.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "tests/ik/ik_fixture.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::ik::test {
namespace {

TEST(IkAllocations, counter_sees_an_allocation) {
  walkreach::linux_support::HeapCounter::begin();
  auto probe = std::make_unique<double>(1.0);
  EXPECT_GE(walkreach::linux_support::HeapCounter::end(), 1u);
  EXPECT_EQ(*probe, 1.0);
}

TEST(IkAllocations, init_and_solve_never_allocate) {
  const Model& m = model::test::hrp2_model();
  auto ik = std::make_unique<IkModel>();
  auto d = std::make_unique<IkData>();
  ASSERT_EQ(init_model(m, IkConfig{}, *ik), IkStatus::ok);
  std::mt19937_64 rng(31);
  std::vector<std::unique_ptr<Generated>> targets;
  for (int k = 0; k < 64; ++k) {
    targets.push_back(std::make_unique<Generated>());
    fill_targets(m, *ik, random_near_half_sitting(m, rng), k % 2 == 0, *targets.back());
    if (k % 8 == 3) targets.back()->targets.right_sole.p.z() -= 0.5;  // beyond reach
    if (k % 8 == 5) targets.back()->targets.left_hand.x() += 2.0;     // unreachable hand
    if (k % 8 == 7) targets.back()->targets.com_x = std::numeric_limits<double>::quiet_NaN();
    if (k % 4 == 1) targets.back()->targets.posture = nullptr;
  }
  ConfigVector q = m.half_sitting;
  int statuses[8] = {};
  walkreach::linux_support::HeapCounter::begin();
  for (int k = 0; k < 10000; ++k) {
    if (k % 1000 == 0) {
      ASSERT_EQ(init_model(m, IkConfig{}, *ik), IkStatus::ok);
    }
    const IkStatus st = solve(*ik, *d, targets[k % targets.size()]->targets, q, k % 3 == 0 ? 0.0 : 0.005, q);
    ++statuses[static_cast<int>(st)];
  }
  const std::uint64_t allocations = walkreach::linux_support::HeapCounter::end();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(q.head(m.nq).allFinite());
  EXPECT_GT(statuses[static_cast<int>(IkStatus::invalid_input)], 0);
}

}  // namespace
}  // namespace walkreach::ik::test
