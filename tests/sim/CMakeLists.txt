# Simulator tests (docs/sim.md). Label sim: runs of the HRP-2 model; unit: fast checks.
if(WALKREACH_HOST_TOOLS)
  walkreach_test(sim_builder_test unit SOURCES sim_builder_test.cpp LIBS wr_sim)
  target_compile_definitions(sim_builder_test PRIVATE WALKREACH_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  walkreach_test(sim_standing_test sim SOURCES sim_standing_test.cpp LIBS wr_sim)
  walkreach_benchmark(bench_sim SOURCES bench_sim.cpp LIBS wr_sim)
endif()
