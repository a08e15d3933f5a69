# `walkreach sim` and the closed-loop run library (docs/sim.md).
# The heap counter is hal/linux's wr_heap_counter (null heap_allocations under sanitizers).
add_library(wr_sim_run STATIC sim_run.cpp)
target_link_libraries(wr_sim_run PUBLIC wr_hal_sim wr_sim wr_control wr_primitives wr_host_model wr_host_demos wr_host_common wr_heap_counter walkreach_host_flags)

target_sources(walkreach PRIVATE sim_command.cpp)
target_link_libraries(walkreach PRIVATE wr_sim_run)
