// The velocity reference of the benchmark walk (tests/wpg/bench_wpg.cpp), also walked by
// tests/wpg/wpg_hessian_cache_test.cpp: straight, faster, turning, sideways, turning back.
#pragma once

#include "firmware/wpg/wpg.hpp"

namespace walkreach::wpg::testing {

inline WpgInput benchmark_walk_reference(double t) {
  if (t < 3.0) return {0.3, 0.0, 0.0};
  if (t < 5.0) return {0.5, 0.0, 0.0};
  if (t < 7.0) return {0.2, 0.0, 0.3};
  if (t < 9.0) return {0.0, 0.1, 0.0};
  return {0.4, 0.0, -0.2};
}

}  // namespace walkreach::wpg::testing
