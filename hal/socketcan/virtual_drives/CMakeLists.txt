# walkreach-sim: the robot as virtual CiA 402 drives on vcan (docs/can.md).
add_executable(walkreach-sim walkreach_sim.cpp)
target_link_libraries(walkreach-sim PRIVATE wr_hal_socketcan wr_canopen wr_control wr_linux walkreach_host_flags)
# The ODE-simulated HRP-2 behind the drives (--robot ode) where the simulator is built
# (wr_sim, added after hal/: the target name is resolved at generate time). The aarch64 and
# other builds without host tools keep only the servo model (--robot servo).
if(WALKREACH_HOST_TOOLS AND NOT WALKREACH_BAREMETAL)
  target_link_libraries(walkreach-sim PRIVATE wr_sim)
  target_compile_definitions(walkreach-sim PRIVATE WALKREACH_SIM_ODE)
endif()
# The report is JSON written with nlohmann/json (nlohmann-json3-dev, header-only and the same
# on every architecture). A cross build sees that one folder of the host's headers through
# a link in its build tree, never the rest of /usr/include.
if(CMAKE_CROSSCOMPILING)
  find_path(WALKREACH_NLOHMANN_JSON_DIR nlohmann/json.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH
            REQUIRED)
  set(json_include ${CMAKE_BINARY_DIR}/host_header_links)
  file(MAKE_DIRECTORY ${json_include})
  file(CREATE_LINK ${WALKREACH_NLOHMANN_JSON_DIR}/nlohmann ${json_include}/nlohmann SYMBOLIC)
  target_include_directories(walkreach-sim SYSTEM PRIVATE ${json_include})
else()
  find_package(nlohmann_json 3.11 REQUIRED)
  target_link_libraries(walkreach-sim PRIVATE nlohmann_json::nlohmann_json)
endif()
