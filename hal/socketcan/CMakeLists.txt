# SocketCAN backend (CiA 402 drives). The far end of the bus, the virtual robot, is sim/virtual_robot.
add_library(wr_hal_socketcan STATIC can_socket.cpp socketcan_hal.cpp)
target_link_libraries(wr_hal_socketcan PUBLIC wr_hal wr_canopen wr_linux PRIVATE walkreach_firmware_flags)
