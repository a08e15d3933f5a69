walkreach_firmware_library(wr_tables table.cpp)
target_link_libraries(wr_tables PUBLIC wr_common)
