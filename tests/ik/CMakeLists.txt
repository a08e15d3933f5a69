# Whole-body IK tests (docs/ik.md "Tests"): targets from forward kinematics of known
# configurations, errors recomputed by forward kinematics, KDL on the same URDF.
# The HRP-2 model comes from sim/robot/hrp2.urdf through the host model builder.
if(NOT WALKREACH_HOST_TOOLS)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(WR_IK_TEST_KDL REQUIRED IMPORTED_TARGET orocos-kdl urdfdom)
find_library(WR_IK_TEST_KDL_PARSER kdl_parser REQUIRED)
set(hrp2_urdf ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf)

walkreach_test(ik_test unit SOURCES ik_test.cpp LIBS wr_ik wr_host_model wr_model)
target_compile_definitions(ik_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

walkreach_test(ik_kdl_test unit SOURCES ik_kdl_test.cpp
  LIBS wr_ik wr_host_model wr_model PkgConfig::WR_IK_TEST_KDL ${WR_IK_TEST_KDL_PARSER})
target_compile_definitions(ik_kdl_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")

# Fast under debug-asan: -O1 keeps asserts and sanitizers.
target_compile_options(ik_test PRIVATE $<$<CONFIG:Debug>:-O1>)
target_compile_options(ik_kdl_test PRIVATE $<$<CONFIG:Debug>:-O1>)

# Zero allocations (interposes malloc / operator new: not with the sanitizers).
if(NOT WALKREACH_SANITIZE)
  walkreach_test(ik_alloc_test unit SOURCES ik_alloc_test.cpp
    LIBS wr_ik wr_host_model wr_model wr_heap_counter)
  target_compile_definitions(ik_alloc_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
endif()

# Benchmarks: IkSolve/walkreach (whole body, warm) and IkSolve/kdl (ChainIkSolverPos_NR_JL
# per leg, both legs) on the same targets, one run.
walkreach_benchmark(bench_ik SOURCES bench_ik.cpp
  LIBS wr_ik wr_host_model wr_model PkgConfig::WR_IK_TEST_KDL ${WR_IK_TEST_KDL_PARSER})
if(TARGET bench_ik)
  target_compile_definitions(bench_ik PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
endif()
