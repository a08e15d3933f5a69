# URDF -> model table (the URDF reader of sim/, wr_robot_description, + a tinyxml2 pre-scan),
# `walkreach model build`, and the model-table describer of `walkreach table check` (docs/model.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(WR_MODEL_TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
pkg_check_modules(WR_MODEL_CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)

add_library(wr_host_model STATIC urdf_model.cpp)
target_link_libraries(wr_host_model
  PUBLIC wr_model wr_host_common walkreach_host_flags
  PRIVATE wr_robot_description PkgConfig::WR_MODEL_TINYXML2 PkgConfig::WR_MODEL_CONSOLE_BRIDGE)

target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/model_cmd.cpp)
target_link_libraries(walkreach PRIVATE wr_host_model)
