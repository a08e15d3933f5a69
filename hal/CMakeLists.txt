# HAL contract (header-only) and its backends.
add_library(wr_hal INTERFACE)
target_link_libraries(wr_hal INTERFACE walkreach_includes)

add_library(wr_hal_mock STATIC mock/mock_hal.cpp)
target_link_libraries(wr_hal_mock PUBLIC wr_hal PRIVATE walkreach_firmware_flags)

# Linux support (clock, sleeps, options, heap counter): every Linux-side program.
if(NOT WALKREACH_BAREMETAL)
  add_subdirectory(linux)
endif()

foreach(backend sim socketcan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
  endif()
endforeach()
