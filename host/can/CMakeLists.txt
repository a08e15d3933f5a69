# CAN host tools: walkreach goal, flash, keygen, monitor, can test-table (docs/can.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
add_library(wr_host_can STATIC can_tools.cpp)
target_link_libraries(wr_host_can PUBLIC wr_hal_socketcan wr_canopen wr_linux walkreach_host_flags)
target_sources(walkreach PRIVATE goal_command.cpp flash_command.cpp monitor_command.cpp dbc.cpp)
target_link_libraries(walkreach PRIVATE wr_host_can PkgConfig::SODIUM)
