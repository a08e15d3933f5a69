# `walkreach wpg` (run the WPG, CSV + plot) and `walkreach wpg gains` (preview-gains table).
target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/wpg_command.cpp)
target_link_libraries(walkreach PRIVATE wr_wpg wr_preview)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/wpg_command.cpp PROPERTIES
  COMPILE_DEFINITIONS WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
