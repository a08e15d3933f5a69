# Shared CMake helpers for walkreach.

# A dropped status is an error in every target: the status enums are [[nodiscard]] types
# and success-reporting bool functions are [[nodiscard]]. A result
# that is rightly dropped is cast to void with a comment saying why.
set(WALKREACH_UNUSED_RESULT_ERROR -Werror=unused-result)

# Flags every firmware target gets: the firmware rules (README "Firmware rules,
# enforced"). EIGEN_NO_MALLOC turns any Eigen heap allocation into an assertion.
add_library(walkreach_firmware_flags INTERFACE)
target_compile_options(walkreach_firmware_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>
  -Wall -Wextra -Wshadow -Wdouble-promotion -Wno-psabi ${WALKREACH_UNUSED_RESULT_ERROR})
target_compile_definitions(walkreach_firmware_flags INTERFACE EIGEN_NO_MALLOC EIGEN_MPL2_ONLY)

# Include root: every header is included by its path from the repository root.
add_library(walkreach_includes INTERFACE)
target_include_directories(walkreach_includes INTERFACE ${PROJECT_SOURCE_DIR})

# walkreach_firmware_library(NAME SOURCES...)
# A pure firmware library: no heap, no exceptions, no RTTI, no I/O. Every such library is
# part of the firmware core that the baremetal-check preset links with no heap.
set_property(GLOBAL PROPERTY WALKREACH_FIRMWARE_CORE_LIBS "")
function(walkreach_firmware_library name)
  add_library(${name} STATIC ${ARGN})
  # The rules are PRIVATE: host code and tests that use a firmware library keep their own
  # flags (exceptions allowed there).
  target_link_libraries(${name} PRIVATE walkreach_firmware_flags PUBLIC walkreach_includes Eigen3::Eigen)
  set_property(GLOBAL APPEND PROPERTY WALKREACH_FIRMWARE_CORE_LIBS ${name})
endfunction()

# Host code: heap and exceptions allowed.
add_library(walkreach_host_flags INTERFACE)
target_compile_options(walkreach_host_flags INTERFACE -Wall -Wextra -Wno-psabi ${WALKREACH_UNUSED_RESULT_ERROR})
target_link_libraries(walkreach_host_flags INTERFACE walkreach_includes)

# walkreach_test(NAME LABEL SOURCES... [LIBS ...])
# A GoogleTest binary registered with ctest under one label (unit, sim, vcan, fuzz, bench).
function(walkreach_test name label)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} walkreach_gtest_main)
  target_compile_options(${name} PRIVATE ${WALKREACH_UNUSED_RESULT_ERROR})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${T_TIMEOUT})
endfunction()

# walkreach_benchmark(NAME SOURCES... LIBS ...)
# A Google Benchmark binary. Registered with ctest under the label "bench" (one quick
# iteration per benchmark, so the binary is known to run); CI excludes that label.
function(walkreach_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT WALKREACH_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${WALKREACH_UNUSED_RESULT_ERROR})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.001)
  set_tests_properties(${name} PROPERTIES LABELS bench)
endfunction()
