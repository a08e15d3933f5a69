# Walking pattern generator: scenarios checked by independent geometry and KKT code.
walkreach_test(wpg_test unit SOURCES wpg_test.cpp LIBS wr_wpg)

# Benchmarks: QpSolve/walkreach (warm), QpSolveCold/walkreach, WpgTick/walkreach.
walkreach_benchmark(bench_wpg SOURCES bench_wpg.cpp LIBS wr_wpg)
