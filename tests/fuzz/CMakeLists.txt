# libFuzzer targets (preset fuzz, clang-14). Each is registered with ctest under the label
# "fuzz" and runs a bounded number of iterations from its seed corpus.
#   walkreach_fuzz_target(NAME SOURCE LIBS... [RUNS n])
set(WALKREACH_FUZZ_RUNS 200000 CACHE STRING "libFuzzer iterations per target in ctest")
function(walkreach_fuzz_target name source)
  cmake_parse_arguments(F "" "RUNS" "LIBS" ${ARGN})
  if(NOT F_RUNS)
    set(F_RUNS ${WALKREACH_FUZZ_RUNS})
  endif()
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                         ${WALKREACH_UNUSED_RESULT_ERROR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBS} walkreach_includes)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
            $<TARGET_FILE:${name}> -runs=${F_RUNS} -max_len=8192 -seed=1 -timeout=10 ${corpus})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 900)
  file(MAKE_DIRECTORY ${corpus})
endfunction()

# The fuzz preset instruments every library for coverage (-fsanitize=fuzzer-no-link).

walkreach_fuzz_target(fuzz_table_container fuzz_table_container.cpp LIBS wr_tables)

# Further targets, one file per module: tests/fuzz/<module>.cmake
file(GLOB module_fuzz_files ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${module_fuzz_files})
  include(${f})
endforeach()
