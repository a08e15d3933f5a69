# Firmware: one folder per stage of the data flow (README "Architecture"). Each folder with a
# CMakeLists.txt defines its library with walkreach_firmware_library().
foreach(stage common tables model qp wpg planner primitives filter ik canopen control)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# Source rules, checked on every build: firmware/ may not use the heap or dynamic-size
# Eigen types (toolchain/check-firmware-rules.sh). A violation fails the build.
add_custom_target(check_firmware_rules ALL
  COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/check-firmware-rules.sh ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Checking firmware/ for heap use, dynamic Eigen types and exceptions"
  VERBATIM)

if(NOT WALKREACH_BAREMETAL AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
