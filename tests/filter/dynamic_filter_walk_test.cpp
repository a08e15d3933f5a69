// Dynamic filter on walks of the HRP-2 model (firmware/filter/dynamic_filter.hpp), the
// expensive tests (thousands of IK solves; not in sanitizer builds, where the unoptimized
// model library makes them take minutes; dynamic_filter_test runs the same code paths
// there on short walks). The independent truth is the realized walk: the motion a
// controller commands (IK per tick of the WPG output plus the correction) re-evaluated
// after the fact by central differences along the ticks and RNEA, never through the
// filter's window: its multibody ZMP error with the correction against without it.
// Figures printed here are in docs/filter.md.
#include "firmware/filter/dynamic_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "tests/filter/filter_fixture.hpp"

namespace walkreach::filter::test {
namespace {

// The filter reduces the error it is meant to reduce: with the correction, the realized
// motion's multibody ZMP is closer to the WPG's reference (a wrong sign would double it).
TEST(DynamicFilter, full_mode_reduces_the_multibody_zmp_error_of_the_realized_walk) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 4.0;
  const Walk w = run_walk(r, filter_config(r, FilterMode::full), spec);
  for (std::size_t k = 0; k < w.status.size(); ++k) ASSERT_EQ(w.status[k], FilterStatus::ok) << "tick " << k;
  const auto off = realized_zmp_error(r, w, 0.0);
  const auto on = realized_zmp_error(r, w, 1.0);
  const std::size_t end = w.wpg.size() - 1;
  const Eigen::Vector2d off_all = rms(off, 200, end), on_all = rms(on, 200, end);  // from the first swing on
  const Eigen::Vector2d off_steady = rms(off, 400, end), on_steady = rms(on, 400, end);
  double max_correction = 0.0;
  for (const auto& c : w.correction) max_correction = std::max(max_correction, c.norm());
  std::printf("realized multibody ZMP error RMS (x, y), 0.2 m/s: t = 1-4 s uncorrected %.2f %.2f mm, corrected %.2f %.2f mm;"
              " t = 2-4 s %.2f %.2f -> %.2f %.2f mm; max correction %.1f mm\n",
              1e3 * off_all.x(), 1e3 * off_all.y(), 1e3 * on_all.x(), 1e3 * on_all.y(), 1e3 * off_steady.x(),
              1e3 * off_steady.y(), 1e3 * on_steady.x(), 1e3 * on_steady.y(), 1e3 * max_correction);
  EXPECT_LT(on_all.x(), 0.6 * off_all.x());
  EXPECT_LT(on_all.y(), 0.8 * off_all.y());
  EXPECT_LT(on_steady.x(), 0.3 * off_steady.x());
  EXPECT_LT(on_steady.y(), 0.5 * off_steady.y());
}

// With the upper body moving, `legs` (upper body frozen inside the filter) compensates the
// legs only: between no filter and the full-body filter (the paper's Fig. 11 ordering).
// The upper-body motion is chosen so that its inertial effect adds to the legs'; one that
// cancels it can make `legs` worse than no filter (printed, not asserted).
TEST(DynamicFilter, legs_mode_lies_between_off_and_full_when_the_upper_body_moves) {
  const Robot& r = hrp2();
  // Realized error RMS over t = 2-4 s; `not_ok` counts the filter's non-ok ticks.
  auto measure = [&](double swing, double chest_phase, FilterMode mode, int* not_ok) {
    WalkSpec spec;
    spec.vx = 0.2;
    spec.duration = 4.0;
    spec.swing = swing;
    spec.chest_phase = chest_phase;
    const Walk w = run_walk(r, filter_config(r, mode), spec);
    if (not_ok) {
      *not_ok = 0;
      for (FilterStatus s : w.status) *not_ok += s != FilterStatus::ok;
    }
    return rms(realized_zmp_error(r, w, 1.0), 400, w.wpg.size() - 1);
  };
  int legs_not_ok = -1;
  const Eigen::Vector2d off = measure(-0.3, 2.57, FilterMode::off, nullptr);
  const Eigen::Vector2d legs = measure(-0.3, 2.57, FilterMode::legs, &legs_not_ok);
  const Eigen::Vector2d full = measure(-0.3, 2.57, FilterMode::full, nullptr);
  std::printf("upper body moving (shoulders 0.3 rad, chest): realized ZMP error RMS x, t = 2-4 s: off %.1f mm, legs %.1f mm,"
              " full %.1f mm\n",
              1e3 * off.x(), 1e3 * legs.x(), 1e3 * full.x());
  EXPECT_EQ(legs_not_ok, 0);
  EXPECT_LT(legs.x(), 0.9 * off.x());
  EXPECT_LT(full.x(), 0.5 * legs.x());
  EXPECT_LT(full.y(), legs.y() + 0.5e-3);
  const Eigen::Vector2d off2 = measure(0.3, 1.0, FilterMode::off, nullptr);
  const Eigen::Vector2d legs2 = measure(0.3, 1.0, FilterMode::legs, nullptr);
  const Eigen::Vector2d full2 = measure(0.3, 1.0, FilterMode::full, nullptr);
  std::printf("upper body cancelling the legs (other phases): off %.1f mm, legs %.1f mm, full %.1f mm\n", 1e3 * off2.x(),
              1e3 * legs2.x(), 1e3 * full2.x());
  EXPECT_LT(full2.x(), 0.5 * off2.x());
}

// The sliding window keeps samples evaluated from earlier WPG solutions; recomputing the
// whole window each tick from the current solution is the reference. The difference is
// measured on the errors the servo sees and on the correction; the bound is loose: the
// correction may differ by a fraction of the ~6 mm it is, and the reused window must still
// do the filter's job on the realized walk.
TEST(DynamicFilter, sliding_window_reuse_against_recomputing_the_window) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 3.0;
  FilterConfig reuse = filter_config(r, FilterMode::full), recompute = reuse;
  recompute.reuse = false;
  const Walk a = run_walk(r, reuse, spec), b = run_walk(r, recompute, spec);
  int evaluated_a = 0, evaluated_b = 0;
  for (std::size_t k = 0; k < a.out.size(); ++k) {
    evaluated_a += a.out[k].samples_evaluated;
    evaluated_b += b.out[k].samples_evaluated;
  }
  const std::size_t end = a.out.size() - 1;
  for (std::size_t from : {std::size_t{200}, std::size_t{400}}) {
    Eigen::Vector2d de = Eigen::Vector2d::Zero(), dc = Eigen::Vector2d::Zero(), e = Eigen::Vector2d::Zero();
    double max_dc = 0.0;
    for (std::size_t k = from; k < end; ++k) {
      const Eigen::Vector2d ea(a.out[k].zmp_error[0], a.out[k].zmp_error[1]);
      const Eigen::Vector2d eb(b.out[k].zmp_error[0], b.out[k].zmp_error[1]);
      de += (ea - eb).cwiseAbs2();
      e += eb.cwiseAbs2();
      dc += (a.correction[k] - b.correction[k]).cwiseAbs2();
      max_dc = std::max(max_dc, (a.correction[k] - b.correction[k]).norm());
    }
    const double n = static_cast<double>(end - from);
    de = (de / n).cwiseSqrt();
    dc = (dc / n).cwiseSqrt();
    e = (e / n).cwiseSqrt();
    const Eigen::Vector2d ra = rms(realized_zmp_error(r, a, 1.0), from, end);
    const Eigen::Vector2d rb = rms(realized_zmp_error(r, b, 1.0), from, end);
    const Eigen::Vector2d r0 = rms(realized_zmp_error(r, a, 0.0), from, end);
    std::printf("reuse vs recompute, t = %.0f-3 s: ZMP error seen RMS %.2f %.2f mm (of %.2f %.2f mm), correction RMS %.3f %.3f mm"
                " (max %.3f mm); realized error off %.2f %.2f, reuse %.2f %.2f, recompute %.2f %.2f mm\n",
                from * 0.005, 1e3 * de.x(), 1e3 * de.y(), 1e3 * e.x(), 1e3 * e.y(), 1e3 * dc.x(), 1e3 * dc.y(),
                1e3 * max_dc, 1e3 * r0.x(), 1e3 * r0.y(), 1e3 * ra.x(), 1e3 * ra.y(), 1e3 * rb.x(), 1e3 * rb.y());
    EXPECT_LT(dc.norm(), 1e-3);
    EXPECT_LT(max_dc, 2e-3);
    EXPECT_LT(ra.x(), 0.6 * r0.x());
    EXPECT_LT(rb.x(), 0.6 * r0.x());
  }
  std::printf("window samples evaluated per tick: reuse %.2f, recompute %.1f\n", evaluated_a / double(a.out.size()),
              evaluated_b / double(b.out.size()));
  EXPECT_LT(evaluated_a, static_cast<int>(1.1 * a.out.size()) + 200);  // one per tick (+ the first window)
}

// More Newton-like steps re-evaluate the window at the predicted correction (every sample,
// every tick; here on the 35 ms grid of jrl-walkgen to keep the test short). The realized
// error stays reduced; the figures are in docs/filter.md.
TEST(DynamicFilter, iterations_relinearize_the_window_and_still_reduce_the_error) {
  const Robot& r = hrp2();
  WalkSpec spec;
  spec.vx = 0.2;
  spec.duration = 3.0;
  const std::size_t from = 200;
  for (int iterations : {1, 2}) {
    FilterConfig c = filter_config(r, FilterMode::full);
    c.sampling_ticks = 7;
    c.iterations = iterations;
    const Walk w = run_walk(r, c, spec);
    for (std::size_t k = 0; k < w.status.size(); ++k) ASSERT_EQ(w.status[k], FilterStatus::ok) << "tick " << k;
    int evaluated = 0;
    for (const auto& o : w.out) evaluated += o.samples_evaluated;
    const Eigen::Vector2d off = rms(realized_zmp_error(r, w, 0.0), from, w.wpg.size() - 1);
    const Eigen::Vector2d on = rms(realized_zmp_error(r, w, 1.0), from, w.wpg.size() - 1);
    std::printf("35 ms grid, %d iteration(s): realized error t = 1-3 s %.2f %.2f -> %.2f %.2f mm, %.1f samples per tick\n",
                iterations, 1e3 * off.x(), 1e3 * off.y(), 1e3 * on.x(), 1e3 * on.y(),
                evaluated / static_cast<double>(w.out.size()));
    EXPECT_LT(on.x(), 0.7 * off.x());
  }
}

}  // namespace
}  // namespace walkreach::filter::test
