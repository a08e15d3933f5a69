# Controller tests (docs/control.md). The closed loop in simulation: tests/sim/walk_cli_test.sh.
walkreach_test(walking_state_test unit SOURCES walking_state_test.cpp LIBS wr_control)
walkreach_test(tick_loop_test unit SOURCES tick_loop_test.cpp LIBS wr_control)
if(WALKREACH_HOST_TOOLS)
  walkreach_benchmark(bench_controller SOURCES bench_controller.cpp
    LIBS wr_control wr_host_primitives wr_host_demos wr_host_model)
  if(TARGET bench_controller)
    target_compile_definitions(bench_controller PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
if(WALKREACH_HOST_TOOLS)
  walkreach_test(walking_controller_test unit SOURCES walking_controller_test.cpp
    LIBS wr_control wr_host_primitives wr_host_demos wr_host_model)
  if(TARGET walking_controller_test)
    target_compile_definitions(walking_controller_test PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
if(WALKREACH_HOST_TOOLS)
  walkreach_test(naive_player_test unit SOURCES naive_player_test.cpp
    LIBS wr_control wr_host_primitives wr_host_demos wr_host_model)
  if(TARGET naive_player_test)
    target_compile_definitions(naive_player_test PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
