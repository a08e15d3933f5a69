# walkreach-sim: the robot as virtual CiA 402 drives on vcan (docs/can.md).
add_executable(walkreach-sim walkreach_sim.cpp)
target_link_libraries(walkreach-sim PRIVATE wr_hal_socketcan wr_canopen wr_control wr_linux walkreach_host_flags)
# The ODE-simulated HRP-2 behind the drives (--robot ode) where the simulator is built
# (wr_sim, added after hal/: the target name is resolved at generate time). The aarch64 and
# other builds without host tools keep only the servo model (--robot servo).
if(WALKREACH_HOST_TOOLS AND NOT WALKREACH_BAREMETAL)
  target_link_libraries(walkreach-sim PRIVATE wr_sim)
  target_compile_definitions(walkreach-sim PRIVATE WALKREACH_SIM_ODE)
endif()
