# Step planner (docs/planner.md "Tests"): on the synthetic primitive table of tests/primitives.
walkreach_test(planner_test unit SOURCES planner_test.cpp LIBS wr_planner wr_primitives wr_tables)
if(NOT WALKREACH_SANITIZE)
  walkreach_test(planner_alloc_test unit SOURCES planner_alloc_test.cpp LIBS wr_planner wr_primitives wr_tables)
  target_link_libraries(planner_alloc_test PRIVATE wr_heap_counter)
endif()
