# walkreach-sim: the robot as virtual CiA 402 drives on vcan (docs/can.md).
add_executable(walkreach-sim walkreach_sim.cpp)
target_link_libraries(walkreach-sim PRIVATE wr_hal_socketcan wr_canopen wr_control walkreach_host_flags)
