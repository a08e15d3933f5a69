# Host tools: one CLI, `walkreach`. Each host folder adds its sources (and commands) to
# the walkreach executable or builds a library the CLI links.
# JSON the tools write and read: nlohmann/json (docs/host.md "Files the tools write").
find_package(nlohmann_json 3.11 REQUIRED)
add_library(wr_host_common STATIC common/table_file.cpp common/json_file.cpp common/csv_writer.cpp common/files.cpp common/process_pool.cpp
                                  common/plot_script.cpp)
target_link_libraries(wr_host_common PUBLIC wr_tables walkreach_host_flags nlohmann_json::nlohmann_json)
# the plot scripts live in the source tree (docs/host.md "Plots")
set_source_files_properties(common/plot_script.cpp PROPERTIES
  COMPILE_DEFINITIONS "WALKREACH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# Command line: CLI11 (docs/host.md "Command line").
find_package(CLI11 2.1 REQUIRED CONFIG)
add_executable(walkreach cli/main.cpp cli/table_check.cpp)
target_link_libraries(walkreach PRIVATE wr_host_common walkreach_host_flags CLI11::CLI11)

foreach(tool model wpg demos primitives can sim eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
