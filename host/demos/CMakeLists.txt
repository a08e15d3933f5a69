# Demonstrations of the drawer task: CSV format and the seeded generator (docs/primitives.md).
# kdl_parser's CMake config pulls in ament (ROS 2), so its library is found directly.
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_library(WALKREACH_KDL_PARSER_LIB kdl_parser REQUIRED)
add_library(wr_host_demos STATIC demo_format.cpp generator.cpp)
target_link_libraries(wr_host_demos PUBLIC walkreach_host_flags
  PRIVATE ${orocos_kdl_LIBRARIES} ${WALKREACH_KDL_PARSER_LIB} ${urdfdom_LIBRARIES})
target_include_directories(wr_host_demos PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(wr_host_demos PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/demos_command.cpp)
target_link_libraries(walkreach PRIVATE wr_host_demos)
