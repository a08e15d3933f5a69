# Learned primitives: table binding, synthesis, training (docs/primitives.md).
walkreach_test(primitives_firmware_test unit SOURCES primitives_firmware_test.cpp LIBS wr_planner wr_primitives wr_tables)
if(WALKREACH_HOST_TOOLS)
  # Trains 4+3 primitives once (seconds in Release, much longer under ASan): label sim.
  # synthesis_reference.cpp: an independent re-implementation of the synthesis, for the tests
  walkreach_test(primitives_training_test sim SOURCES primitives_training_test.cpp synthesis_reference.cpp
                 LIBS wr_host_primitives wr_host_model)
  target_compile_definitions(primitives_training_test PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(NOT WALKREACH_SANITIZE)
  walkreach_test(primitives_alloc_test unit SOURCES primitives_alloc_test.cpp LIBS wr_planner wr_primitives wr_tables)
  target_link_libraries(primitives_alloc_test PRIVATE wr_heap_counter)
endif()
walkreach_benchmark(bench_primitives SOURCES bench_primitives.cpp LIBS wr_planner wr_primitives wr_tables)
