# Bare-metal link check (preset baremetal-check): the whole firmware core, linked for a
# Cortex-M7 with a runtime that has no heap. The build succeeding is the check; ctest
# additionally proves that a heap allocation is a link error.
get_property(core_libs GLOBAL PROPERTY WALKREACH_FIRMWARE_CORE_LIBS)
set(link_script ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld)

add_executable(firmware_core_baremetal image.cpp runtime.c)
target_link_libraries(firmware_core_baremetal PRIVATE walkreach_firmware_flags walkreach_includes Eigen3::Eigen
  -Wl,--whole-archive ${core_libs} -Wl,--no-whole-archive)
target_link_options(firmware_core_baremetal PRIVATE -T${link_script} -Wl,--no-gc-sections
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/firmware_core_baremetal.map)
set_target_properties(firmware_core_baremetal PROPERTIES SUFFIX .elf LINK_DEPENDS ${link_script})
add_custom_command(TARGET firmware_core_baremetal POST_BUILD
  COMMAND arm-none-eabi-size $<TARGET_FILE:firmware_core_baremetal>
  COMMENT "Firmware core image size (text = flash, data+bss = static RAM)")

add_executable(baremetal_negative_alloc EXCLUDE_FROM_ALL negative_alloc.cpp runtime.c)
target_link_libraries(baremetal_negative_alloc PRIVATE walkreach_firmware_flags)
target_link_options(baremetal_negative_alloc PRIVATE -T${link_script})

add_test(NAME baremetal_core_links_without_heap
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_core_image.sh ${CMAKE_BINARY_DIR}
          $<TARGET_FILE:firmware_core_baremetal> arm-none-eabi-nm)
set_tests_properties(baremetal_core_links_without_heap PROPERTIES LABELS unit)
add_test(NAME baremetal_link_rejects_heap_use
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target baremetal_negative_alloc)
set_tests_properties(baremetal_link_rejects_heap_use PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "undefined reference to `_sbrk'")
