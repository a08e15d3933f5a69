# SocketCAN backend (CiA 402 drives) and the virtual drives program walkreach-sim.
add_library(wr_hal_socketcan STATIC can_socket.cpp socketcan_hal.cpp)
target_link_libraries(wr_hal_socketcan PUBLIC wr_hal wr_canopen wr_linux PRIVATE walkreach_firmware_flags)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/virtual_drives/CMakeLists.txt)
  add_subdirectory(virtual_drives)
endif()
