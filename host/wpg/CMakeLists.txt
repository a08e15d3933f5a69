# `walkreach wpg` (run the WPG, CSV + plot) and `walkreach wpg gains` (preview-gains table).
target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/wpg_command.cpp)
target_link_libraries(walkreach PRIVATE wr_wpg wr_preview)
