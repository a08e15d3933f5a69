# Walking pattern generator (Herdt 2010 MPC) and Kajita preview control.
walkreach_firmware_library(wr_wpg wpg.cpp wpg_table.cpp preview_control.cpp)
target_link_libraries(wr_wpg PUBLIC wr_qp wr_common wr_tables)
