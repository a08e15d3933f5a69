# Walking pattern generator (Herdt 2010 MPC); Kajita preview control is in firmware/filter/.
walkreach_firmware_library(wr_wpg wpg.cpp gait_schedule.cpp wpg_qp.cpp wpg_table.cpp wpg_preview.cpp)
target_link_libraries(wr_wpg PUBLIC wr_qp wr_common wr_tables)
# Debug (the debug-asan preset): -O1 keeps asserts and sanitizers but inlines Eigen, so the
# unit tests stay fast (-O0 Eigen is about 10x slower).
target_compile_options(wr_wpg PRIVATE $<$<CONFIG:Debug>:-O1>)
