// The WPG's Hessian cache (WpgData::hessian_cache, docs/wpg.md "1.1 Incremental build"):
// walks with the cache and with it disabled give bit-identical outputs, Hessians and
// factors tick by tick (start, reference changes, turning, stop, standing, restart, another
// step duration); steady walking re-uses every factor; a schedule change (start or stop
// request, another model) is a new phase, never a stale factor; a failed factorization is
// reported and not cached.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware/wpg/wpg.hpp"
#include "tests/wpg/walk_reference.hpp"

namespace walkreach::wpg {
namespace {

template <typename A>
bool same_bits(const A& a, const A& b) {
  return std::memcmp(&a, &b, sizeof(A)) == 0;
}

int phases_cached(const HessianCache& cache) {
  int n = 0;
  for (const HessianPhase& p : cache.phases) n += p.used ? 1 : 0;
  return n;
}

// Every output field the walk is made of, compared bit for bit.
void expect_same_output(const WpgOutput& a, const WpgOutput& b, int tick) {
  ASSERT_TRUE(same_bits(a.com_pos, b.com_pos)) << "tick " << tick;
  ASSERT_TRUE(same_bits(a.com_vel, b.com_vel)) << "tick " << tick;
  ASSERT_TRUE(same_bits(a.com_acc, b.com_acc)) << "tick " << tick;
  ASSERT_TRUE(same_bits(a.zmp, b.zmp)) << "tick " << tick;
  for (const auto& [fa, fb] : {std::pair{a.left, b.left}, std::pair{a.right, b.right}, std::pair{a.planned[0], b.planned[0]},
                               std::pair{a.planned[1], b.planned[1]}}) {
    ASSERT_TRUE(same_bits(fa.x, fb.x) && same_bits(fa.y, fb.y) && same_bits(fa.z, fb.z) && same_bits(fa.yaw, fb.yaw))
        << "tick " << tick;
  }
  ASSERT_EQ(a.phase, b.phase) << "tick " << tick;
  ASSERT_EQ(a.gait, b.gait) << "tick " << tick;
  ASSERT_EQ(a.step_index, b.step_index) << "tick " << tick;
  ASSERT_TRUE(same_bits(a.trunk_yaw, b.trunk_yaw)) << "tick " << tick;
  ASSERT_EQ(a.qp_status, b.qp_status) << "tick " << tick;
  ASSERT_EQ(a.qp_iterations, b.qp_iterations) << "tick " << tick;
  ASSERT_TRUE(same_bits(a.velocity_scale, b.velocity_scale)) << "tick " << tick;
}

struct Twins {
  WpgData cached, uncached;
};

// Walks both twins (the same model, the same requests) and compares them every tick.
// Returns through `stood` whether the walk came to a stand on the way.
void walk_both(const WpgModel& model, Twins& w, double duration, double stop_at, double restart_at, bool& stood) {
  stood = false;
  const int ticks = static_cast<int>(std::lround(duration / model.config.control_period));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * model.config.control_period;
    if (std::fabs(t - stop_at) < 0.5 * model.config.control_period) {
      request_stop(w.cached, 1);
      request_stop(w.uncached, 1);
    }
    if (std::fabs(t - restart_at) < 0.5 * model.config.control_period) {
      request_start(w.cached);
      request_start(w.uncached);
    }
    WpgOutput a, b;
    ASSERT_EQ(tick(model, w.cached, testing::benchmark_walk_reference(t), a),
              tick(model, w.uncached, testing::benchmark_walk_reference(t), b)) << "tick " << k;
    ASSERT_NO_FATAL_FAILURE(expect_same_output(a, b, k));
    stood = stood || (k > 0 && a.gait == GaitState::standing);
    ASSERT_TRUE(same_bits(w.cached.H, w.uncached.H)) << "tick " << k;
    ASSERT_TRUE(same_bits(w.cached.L, w.uncached.L)) << "tick " << k;
  }
}

void start_both(const WpgModel& model, Twins& w) {
  ASSERT_EQ(init(model, w.cached), Status::ok);
  ASSERT_EQ(init(model, w.uncached), Status::ok);
  w.uncached.hessian_cache.enabled = false;
  request_start(w.cached);
  request_start(w.uncached);
}

TEST(WpgHessianCache, walks_with_and_without_the_cache_are_bit_identical) {
  static WpgModel model, slow_model;
  ASSERT_EQ(init_model(WpgConfig{}, model), Status::ok);
  WpgConfig slow;
  slow.single_support = 0.6;  // another step duration: 0.7 s steps
  slow.start_double_support = 0.3;
  ASSERT_EQ(init_model(slow, slow_model), Status::ok);
  static Twins w;
  // Walk, stop after one more step at 10 s, stand, walk again from 13 s.
  ASSERT_NO_FATAL_FAILURE(start_both(model, w));
  bool stood = false;
  ASSERT_NO_FATAL_FAILURE(walk_both(model, w, 16.0, 10.0, 13.0, stood));
  EXPECT_TRUE(stood);
  EXPECT_EQ(w.cached.gait, GaitState::walking);  // walking again after the restart
  const HessianCache& cache = w.cached.hessian_cache;
  EXPECT_EQ(w.uncached.hessian_cache.hits + w.uncached.hessian_cache.misses, 0u);
  EXPECT_GT(cache.hits, cache.misses);  // the cache is exercised, not bypassed
  std::printf("default steps: %llu hits, %llu misses (%.1f %% hits), %d phases cached\n",
              static_cast<unsigned long long>(cache.hits), static_cast<unsigned long long>(cache.misses),
              100.0 * cache.hits / (cache.hits + cache.misses), phases_cached(cache));
  // The same data re-initialized with another step duration: nothing of the first model's
  // cache survives init().
  ASSERT_NO_FATAL_FAILURE(start_both(slow_model, w));
  EXPECT_EQ(phases_cached(cache), 0);
  EXPECT_EQ(cache.hits + cache.misses, 0u);
  ASSERT_NO_FATAL_FAILURE(walk_both(slow_model, w, 12.0, 8.0, -1.0, stood));
  EXPECT_TRUE(stood);
  EXPECT_GT(cache.hits, cache.misses);
  std::printf("0.7 s steps:   %llu hits, %llu misses, %d phases cached\n", static_cast<unsigned long long>(cache.hits),
              static_cast<unsigned long long>(cache.misses), phases_cached(cache));
}

TEST(WpgHessianCache, a_start_request_is_a_new_phase) {
  static WpgModel model;
  ASSERT_EQ(init_model(WpgConfig{}, model), Status::ok);
  static WpgData d;
  ASSERT_EQ(init(model, d), Status::ok);
  WpgOutput o;
  // Standing: one phase, factored once.
  for (int k = 0; k < 100; ++k) ASSERT_EQ(tick(model, d, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
  EXPECT_EQ(d.hessian_cache.misses, 1u);
  EXPECT_EQ(d.hessian_cache.hits, 99u);
  // A start: the samples are no longer standing and the footsteps enter the ZMP centres.
  request_start(d);
  ASSERT_EQ(tick(model, d, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
  EXPECT_EQ(d.hessian_cache.misses, 2u);
}

TEST(WpgHessianCache, steady_walking_reuses_every_factor_and_a_stop_is_a_new_phase) {
  static WpgModel model;
  ASSERT_EQ(init_model(WpgConfig{}, model), Status::ok);
  static WpgData d;
  ASSERT_EQ(init(model, d), Status::ok);
  request_start(d);
  WpgOutput o;
  // The first step (long double support) and the second one are new phases; from then on
  // every step repeats the phases of the last.
  for (int k = 0; k < 800; ++k) ASSERT_EQ(tick(model, d, {0.3, 0.0, 0.0}, o), WpgStatus::ok);
  std::uint64_t misses = d.hessian_cache.misses;
  for (int k = 0; k < 320; ++k) ASSERT_EQ(tick(model, d, {0.3, 0.0, 0.1}, o), WpgStatus::ok);
  EXPECT_EQ(d.hessian_cache.misses, misses) << "two steps of steady walking (and turning) re-use every factor";
  // A stop: the samples after the closing step become standing, and the closing footstep
  // covers the samples beyond it. The very next tick must not reuse the walking factor.
  misses = d.hessian_cache.misses;
  request_stop(d, 0);
  // Only the cache is checked here. The status is not: at this phase the immediate stop's
  // QP is infeasible and the tick falls back (qp_fallback).
  static_cast<void>(tick(model, d, {0.3, 0.0, 0.0}, o));
  EXPECT_EQ(d.hessian_cache.misses, misses + 1);
}

TEST(WpgHessianCache, a_failed_factorization_is_reported_and_not_cached) {
  // No ZMP centring and an almost zero footstep regularization: the footstep pivots are
  // 1e-30, the squared pivots span far more than the factorization accepts.
  WpgConfig c;
  c.beta = 0.0;
  c.footstep_regularization = 1e-30;
  static WpgModel model;
  ASSERT_EQ(init_model(c, model), Status::ok);
  static WpgData d;
  ASSERT_EQ(init(model, d), Status::ok);
  WpgOutput o;
  const WpgStatus st = tick(model, d, {0.0, 0.0, 0.0}, o);
  EXPECT_EQ(o.qp_status, qp::QpStatus::ill_conditioned);
  EXPECT_EQ(d.last_qp_status, qp::QpStatus::ill_conditioned);
  EXPECT_EQ(st, WpgStatus::fallback_exhausted);  // no plan yet to fall back on
  EXPECT_EQ(phases_cached(d.hessian_cache), 0);
  EXPECT_TRUE(std::isfinite(o.com_pos[0]) && std::isfinite(o.com_pos[1]));
  // The next tick factors again (nothing stale), and fails again.
  EXPECT_EQ(tick(model, d, {0.0, 0.0, 0.0}, o), WpgStatus::fallback_exhausted);
  EXPECT_EQ(o.qp_status, qp::QpStatus::ill_conditioned);
  EXPECT_EQ(d.hessian_cache.misses, 2u);
}

}  // namespace
}  // namespace walkreach::wpg
