# `walkreach sim` and the closed-loop run library (docs/sim.md).
add_library(wr_heap_counter STATIC heap_counter.cpp)
target_link_libraries(wr_heap_counter PUBLIC walkreach_host_flags)
if(WALKREACH_SANITIZE)
  # AddressSanitizer interposes malloc itself: no counter, heap_allocations reported as null
  target_compile_definitions(wr_heap_counter PRIVATE WALKREACH_NO_HEAP_INTERPOSE)
endif()

add_library(wr_sim_run STATIC sim_run.cpp)
target_link_libraries(wr_sim_run PUBLIC wr_hal_sim wr_sim wr_control wr_heap_counter walkreach_host_flags)

target_sources(walkreach PRIVATE sim_command.cpp)
target_link_libraries(walkreach PRIVATE wr_sim_run)
set_source_files_properties(sim_command.cpp PROPERTIES COMPILE_DEFINITIONS "WALKREACH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
