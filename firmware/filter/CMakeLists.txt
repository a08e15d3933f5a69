# Kajita preview control (gains, servo, table of kind preview_gains): its own library, so
# that tools that only need the gains (walkreach wpg gains) do not pull in the IK.
walkreach_firmware_library(wr_preview preview_control.cpp)
target_link_libraries(wr_preview PUBLIC wr_tables wr_common)
target_compile_options(wr_preview PRIVATE $<$<CONFIG:Debug>:-O1>)
