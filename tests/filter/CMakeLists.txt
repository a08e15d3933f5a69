# Dynamic filter and Kajita preview control (docs/filter.md "Tests").
walkreach_test(preview_control_test unit SOURCES preview_control_test.cpp LIBS wr_preview)
# The WPG's predicted trajectory (firmware/wpg/wpg_preview.hpp), what the window is made of.
walkreach_test(wpg_preview_test unit SOURCES wpg_preview_test.cpp LIBS wr_wpg)
# Fast under debug-asan: -O1 keeps asserts and sanitizers.
target_compile_options(preview_control_test PRIVATE $<$<CONFIG:Debug>:-O1>)
target_compile_options(wpg_preview_test PRIVATE $<$<CONFIG:Debug>:-O1>)

# The filter itself needs the IK (firmware/ik) and, for the HRP-2 model, the host model
# builder (sim/robot/hrp2.urdf), as tests/model and tests/ik.
if(WALKREACH_HOST_TOOLS AND TARGET wr_filter)
  set(hrp2_urdf ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf)
  walkreach_test(dynamic_filter_test unit SOURCES dynamic_filter_test.cpp LIBS wr_filter wr_host_model)
  target_compile_definitions(dynamic_filter_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
  target_compile_options(dynamic_filter_test PRIVATE $<$<CONFIG:Debug>:-O1>)
  # The walks that measure the error reduction: thousands of IK solves; in the sanitizer
  # builds (unoptimized model library) they would take a quarter of an hour.
  if(NOT WALKREACH_SANITIZE)
    walkreach_test(dynamic_filter_walk_test unit SOURCES dynamic_filter_walk_test.cpp LIBS wr_filter wr_host_model)
    target_compile_definitions(dynamic_filter_walk_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
  endif()

  # Zero allocations (interposes malloc / operator new: not with the sanitizers).
  if(NOT WALKREACH_SANITIZE)
    walkreach_test(filter_alloc_test unit SOURCES filter_alloc_test.cpp
      LIBS wr_filter wr_host_model wr_heap_counter)
    target_compile_definitions(filter_alloc_test PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
  endif()

  # Benchmark: DynamicFilterTick/walkreach (one filter tick of a walking sequence).
  walkreach_benchmark(bench_filter SOURCES bench_filter.cpp LIBS wr_filter wr_host_model)
  if(TARGET bench_filter)
    target_compile_definitions(bench_filter PRIVATE WALKREACH_HRP2_URDF="${hrp2_urdf}")
  endif()
endif()
