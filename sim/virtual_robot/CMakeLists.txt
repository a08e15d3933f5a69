# walkreach-virtual-robot: the far end of the bus, the ODE HRP-2 (or the servo-only model)
# as virtual CiA 402 drives and sensor nodes on vcan (docs/can.md "The virtual robot").
# Host builds only: the cross builds' vcan tests run this build's (tests/vcan).
add_executable(walkreach-virtual-robot walkreach_virtual_robot.cpp)
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(walkreach-virtual-robot PRIVATE wr_sim wr_hal_socketcan wr_canopen wr_linux walkreach_host_flags
                      nlohmann_json::nlohmann_json)
