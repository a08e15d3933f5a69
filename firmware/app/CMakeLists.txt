add_executable(walkreach-controller main.cpp can_runtime.cpp slot_files.cpp)
target_link_libraries(walkreach-controller PRIVATE wr_control wr_tables wr_canopen wr_hal_mock wr_hal_socketcan
                      wr_linux wr_heap_counter walkreach_firmware_flags)
find_package(Threads REQUIRED)
target_link_libraries(walkreach-controller PRIVATE Threads::Threads)
