# Simulator tests (docs/sim.md). Label sim: runs of the HRP-2 model; unit: fast checks.
if(WALKREACH_HOST_TOOLS)
  walkreach_test(sim_builder_test unit SOURCES sim_builder_test.cpp LIBS wr_sim)
  target_compile_definitions(sim_builder_test PRIVATE WALKREACH_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  walkreach_test(sim_standing_test sim SOURCES sim_standing_test.cpp LIBS wr_sim)
  walkreach_test(sim_motion_test sim SOURCES sim_motion_test.cpp LIBS wr_sim_run)
  walkreach_test(sim_scene_test sim SOURCES sim_scene_test.cpp LIBS wr_sim)
  walkreach_test(sim_heading_test sim SOURCES sim_heading_test.cpp LIBS wr_sim)
  walkreach_test(sim_hal_test unit SOURCES sim_hal_test.cpp LIBS wr_hal_sim)
  walkreach_test(sim_fall_test sim SOURCES sim_fall_test.cpp LIBS wr_hal_sim)
  walkreach_test(sim_determinism_test sim SOURCES sim_determinism_test.cpp LIBS wr_sim_run)
  if(TARGET wr_host_model)
    walkreach_test(sim_zmp_model_test sim SOURCES sim_zmp_model_test.cpp LIBS wr_sim wr_host_model wr_model)
  endif()

  # bad input to `walkreach sim`: one-line errors, no crash
  add_test(NAME sim_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh $<TARGET_FILE:walkreach>
           ${CMAKE_CURRENT_BINARY_DIR}/sim_cli_test)
  set_tests_properties(sim_cli_test PROPERTIES LABELS unit TIMEOUT 120)

  # the walk to the drawer from the CLI: bad goals refused with their reason, determinism,
  # no allocation in the closed-loop tick (docs/control.md)
  add_test(NAME walk_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/walk_cli_test.sh $<TARGET_FILE:walkreach>
           ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf ${CMAKE_CURRENT_BINARY_DIR}/walk_cli_test)
  set_tests_properties(walk_cli_test PROPERTIES LABELS sim TIMEOUT 600)

  # the whole task on a set of goals, judged from the simulation (docs/control.md "Goal
  # sets"). Not in the sanitizer builds: seven 20 s walks there take a quarter of an hour,
  # and their unoptimized floating point walks a different (chaotic) trajectory.
  if(NOT WALKREACH_SANITIZE)
    add_test(NAME walk_goals_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/walk_goals_test.sh $<TARGET_FILE:walkreach>
             ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf ${CMAKE_CURRENT_BINARY_DIR}/walk_goals_test)
    # it runs two simulations at once: PROCESSORS 2 keeps ctest -j2 from running another test
    # beside it (beside it vcan_can_flash's UML starved and its download timed out, 2026-12-25)
    set_tests_properties(walk_goals_test PROPERTIES LABELS sim TIMEOUT 900 PROCESSORS 2)
  endif()

  if(TARGET wr_host_model)
    walkreach_benchmark(bench_sim SOURCES bench_sim.cpp LIBS wr_sim wr_host_model wr_model)
  endif()
endif()
