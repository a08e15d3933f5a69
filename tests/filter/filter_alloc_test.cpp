// Zero heap allocations in the dynamic filter (README "Firmware rules, enforced"):
// preview gains, filter model and data init, and 1200 ticks of WPG + filter (walking, a
// NaN input with the reset that follows, recovery) inside the counted window, in the
// modes full and legs and with a second iteration on the 35 ms grid. The robot model and
// the IK are built before the window (host code: the URDF reader allocates).
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/filter/filter_fixture.hpp"
#include "hal/linux/heap_counter.hpp"

namespace walkreach::filter::test {
namespace {

TEST(FilterAllocation, zero_allocations_over_1200_filter_ticks) {
  const Robot& r = hrp2();
  static wpg::WpgModel wm;
  static wpg::WpgData wd;
  static PreviewGains gains;
  static FilterModel fm;
  static FilterData fd;
  static UpperMotion um;
  um.robot = &r;
  um.swing = 0.2;
  FilterInput in;
  in.wpg_model = &wm;
  in.wpg_data = &wd;
  in.upper = UpperBodySource{upper_sample, &um};
  const FilterConfig configs[3] = {filter_config(r, FilterMode::full), filter_config(r, FilterMode::legs),
                                   [&] {
                                     FilterConfig c = filter_config(r, FilterMode::full);
                                     c.sampling_ticks = 7;
                                     c.iterations = 2;
                                     return c;
                                   }()};
  int ok_ticks = 0, setup_ok = 0;
  wpg::WpgOutput wo;
  FilterOutput out;
  linux_support::HeapCounter::begin();
  for (const FilterConfig& c : configs) {
    PreviewConfig pc;
    pc.com_height = c.com_height;
    pc.r = c.r;
    pc.preview_samples = 140;
    setup_ok += compute_preview_gains(pc, gains) == PreviewStatus::ok;
    setup_ok += init_model(c, *r.model, *r.ik, fm, &gains) == FilterStatus::ok;
    setup_ok += init(fm, fd) == FilterStatus::ok;
    setup_ok += wpg::init_model(wpg_config(r), wm) == Status::ok;
    setup_ok += wpg::init(wm, wd, r.left, r.right) == Status::ok;
    wpg::request_start(wd);
    for (int k = 0; k < 400; ++k) {
      EXPECT_EQ(wpg::tick(wm, wd, wpg::WpgInput{0.2, 0.0, 0.0}, wo), wpg::WpgStatus::ok);
      um.now = wd.time;
      um.poison = k == 250;
      if (tick(fm, fd, in, out) == FilterStatus::ok) ++ok_ticks;
    }
  }
  const std::uint64_t allocations = linux_support::HeapCounter::end();
  std::printf("heap allocations over 1200 filter ticks: %llu (%d ok ticks)\n",
              static_cast<unsigned long long>(allocations), ok_ticks);
  EXPECT_EQ(setup_ok, 15);
  EXPECT_EQ(ok_ticks, 1197);  // one NaN tick per run
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace walkreach::filter::test
