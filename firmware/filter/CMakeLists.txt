# Kajita preview control (gains, servo, table of kind preview_gains): its own library, so
# that tools that only need the gains (walkreach wpg gains) do not pull in the IK.
walkreach_firmware_library(wr_preview preview_control.cpp)
target_link_libraries(wr_preview PUBLIC wr_tables wr_common)
target_compile_options(wr_preview PRIVATE $<$<CONFIG:Debug>:-O1>)

# Dynamic filter (docs/filter.md): WPG prediction -> IK -> RNEA -> preview control.
# Needs the IK stage (firmware/ik).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../ik/CMakeLists.txt)
  walkreach_firmware_library(wr_filter dynamic_filter.cpp)
  target_link_libraries(wr_filter PUBLIC wr_preview wr_wpg wr_ik wr_model)
  target_compile_options(wr_filter PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
