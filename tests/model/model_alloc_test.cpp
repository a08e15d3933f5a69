// Zero heap allocations in the model algorithms and the table loader (README "Firmware
// rules, enforced"), counted by interposing malloc / operator new over 10,000 calls.
#include <gtest/gtest.h>

#include <memory>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "tests/model/model_test_util.hpp"
#include "tests/model/synthetic_model.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::model::test {
namespace {

TEST(ModelAllocations, counter_sees_an_allocation) {
  linux_support::HeapCounter::begin();
  auto probe = std::make_unique<double>(1.0);
  EXPECT_GE(linux_support::HeapCounter::end(), 1u);
  EXPECT_EQ(*probe, 1.0);
}

TEST(ModelAllocations, algorithms_and_loader_never_allocate) {
  static std::uint8_t buffer[16384];
  const std::size_t size = build_synthetic_model_table(buffer, sizeof buffer);
  auto model = std::make_unique<Model>();
  auto data = std::make_unique<Data>();
  tables::TableView view;
  ASSERT_EQ(view.parse(buffer, size), tables::TableStatus::ok);
  ASSERT_EQ(load_model(view, *model), ModelStatus::ok);
  std::mt19937_64 rng(41);
  const State st = random_state(*model, rng);  // drawn before counting
  Matrix6x J;
  Vector3 zmp;
  double sink = 0.0;
  linux_support::HeapCounter::begin();
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(view.parse(buffer, size), tables::TableStatus::ok);
    ASSERT_EQ(load_model(view, *model), ModelStatus::ok);
    const ConfigVector& q = model->half_sitting;
    sink += rnea(*model, *data, q, st.v, st.a)[6];
    sink += gravity_torques(*model, *data, q)[7];
    sink += jacobian_center_of_mass(*model, *data, q)(0, 6);
    sink += centroidal_momentum(*model, *data, q, st.v)[0];
    forward_kinematics(*model, *data, q);
    update_frame_placements(*model, *data);
    frame_jacobian(*model, *data, 5, J);
    sink += J(0, 6);
    ASSERT_EQ(multibody_zmp(*model, *data, q, st.v, st.a, 0.0, zmp), ModelStatus::ok);
    sink += zmp.x();
  }
  const std::uint64_t allocations = linux_support::HeapCounter::end();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace walkreach::model::test
