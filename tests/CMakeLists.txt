# Tests. Labels: unit, sim, vcan, fuzz, bench (README "Build presets").
if(WALKREACH_BAREMETAL)
  add_subdirectory(baremetal)
  return()
endif()

if(WALKREACH_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# GoogleTest: Debian's package; cross builds compile it from its sources in /usr/src.
if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  add_library(walkreach_gtest_main INTERFACE)
  target_link_libraries(walkreach_gtest_main INTERFACE gtest_main)
else()
  find_package(GTest REQUIRED)
  add_library(walkreach_gtest_main INTERFACE)
  target_link_libraries(walkreach_gtest_main INTERFACE GTest::gtest_main)
endif()
if(WALKREACH_BENCHMARKS AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
else()
  set(WALKREACH_BENCHMARKS OFF)
endif()

add_subdirectory(unit)
add_subdirectory(vcan)
# One folder per stage, mirroring firmware/ and host/: added when present.
foreach(stage model qp wpg sim planner primitives can filter ik control host eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# The folder dependency rules of docs/architecture.md, on the whole repository, and the
# proof that the check catches a forbidden include (tests/architecture/fixture).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME include_rules_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/include_rules.py
                                           ${PROJECT_SOURCE_DIR}/docs/architecture.md ${PROJECT_SOURCE_DIR})
  add_test(NAME include_rules_catch_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/include_rules_catch_test.sh
                                                 ${PROJECT_SOURCE_DIR}/docs/architecture.md)
  set_tests_properties(include_rules_test include_rules_catch_test PROPERTIES LABELS unit)
endif()
