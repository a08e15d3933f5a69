# Walking pattern generator: scenarios checked by independent geometry and KKT code.
walkreach_test(wpg_test unit SOURCES wpg_test.cpp LIBS wr_wpg)
# Fast under debug-asan: -O1 keeps asserts and sanitizers.
target_compile_options(wpg_test PRIVATE $<$<CONFIG:Debug>:-O1>)
# The Hessian cache: bit-identical walks with and without it, phases kept apart.
walkreach_test(wpg_hessian_cache_test unit SOURCES wpg_hessian_cache_test.cpp LIBS wr_wpg)
target_compile_options(wpg_hessian_cache_test PRIVATE $<$<CONFIG:Debug>:-O1>)

# Benchmarks: QpSolve/walkreach (warm), QpSolveCold/walkreach, WpgTick/walkreach.
walkreach_benchmark(bench_wpg SOURCES bench_wpg.cpp LIBS wr_wpg)

# Zero allocations (interposes malloc / operator new: not with the sanitizers).
if(NOT WALKREACH_SANITIZE)
  walkreach_test(wpg_alloc_test unit SOURCES wpg_alloc_test.cpp
                 LIBS wr_wpg wr_heap_counter)
endif()
