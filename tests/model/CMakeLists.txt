# Model tests (docs/model.md "Tests"). Every test compares with an independent reference:
# KDL on the same URDF, finite differences, physical invariants.
# Firmware only (synthetic table): also built for aarch64 and run under qemu.
walkreach_test(model_firmware_test unit SOURCES model_firmware_test.cpp LIBS wr_model)
# Zero allocations; the counter interposes malloc, as AddressSanitizer does: not in sanitizer builds.
if(NOT WALKREACH_SANITIZE)
  walkreach_test(model_alloc_test unit SOURCES model_alloc_test.cpp
    LIBS wr_model wr_heap_counter)
endif()

if(WALKREACH_HOST_TOOLS)
  # kdl_parser's pkg-config / CMake files pull in ROS packages: find the library directly.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(WR_MODEL_TEST_KDL REQUIRED IMPORTED_TARGET orocos-kdl urdfdom)
  find_library(WR_MODEL_TEST_KDL_PARSER kdl_parser REQUIRED)
  set(hrp2_urdf ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf)

  walkreach_test(model_kdl_test unit SOURCES model_kdl_test.cpp LIBS wr_host_model wr_model PkgConfig::WR_MODEL_TEST_KDL ${WR_MODEL_TEST_KDL_PARSER})
  target_compile_definitions(model_kdl_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

  walkreach_test(model_random_tree_test unit SOURCES model_random_tree_test.cpp
    LIBS wr_host_model wr_model PkgConfig::WR_MODEL_TEST_KDL ${WR_MODEL_TEST_KDL_PARSER})
  target_compile_definitions(model_random_tree_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

  walkreach_test(model_properties_test unit SOURCES model_properties_test.cpp LIBS wr_host_model wr_model)
  target_compile_definitions(model_properties_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

  walkreach_test(model_table_test unit SOURCES model_table_test.cpp LIBS wr_host_model wr_model PkgConfig::WR_MODEL_TEST_KDL)
  target_compile_definitions(model_table_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

  # The CLI end to end: model build, table check, and bad inputs -> one-line error, exit 1.
  add_test(NAME model_cli_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/model_cli_test.sh $<TARGET_FILE:walkreach> ${hrp2_urdf}
            ${CMAKE_CURRENT_BINARY_DIR}/model_cli_test)
  set_tests_properties(model_cli_test PROPERTIES LABELS unit)

  # Benchmarks: the firmware model and KDL on the same URDF and states, one run.
  walkreach_benchmark(bench_dynamics SOURCES bench_dynamics.cpp
    LIBS wr_host_model wr_model PkgConfig::WR_MODEL_TEST_KDL ${WR_MODEL_TEST_KDL_PARSER})
  if(TARGET bench_dynamics)
    target_compile_definitions(bench_dynamics PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
  endif()
endif()
