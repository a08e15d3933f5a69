walkreach_test(table_container_test unit SOURCES table_container_test.cpp LIBS wr_tables)
walkreach_test(checksum_test unit SOURCES checksum_test.cpp LIBS wr_common)
walkreach_test(mock_hal_test unit SOURCES mock_hal_test.cpp LIBS wr_hal_mock)
walkreach_test(controller_test unit SOURCES controller_test.cpp LIBS wr_control)

# Zero heap allocations over 10,000 controller ticks. The test interposes malloc and
# operator new, which AddressSanitizer also does: not built in sanitizer builds.
if(NOT WALKREACH_SANITIZE)
  walkreach_test(alloc_count_test unit SOURCES alloc_count_test.cpp LIBS wr_control wr_tables wr_hal_mock)
  target_link_libraries(alloc_count_test PRIVATE wr_heap_counter)
endif()

# The source-rule check catches every known violation, and firmware/ is clean.
add_test(NAME firmware_rules_catch_violations
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware_rules_test.sh
          ${PROJECT_SOURCE_DIR}/toolchain/check-firmware-rules.sh
          ${CMAKE_CURRENT_SOURCE_DIR}/firmware_rules_fixture ${PROJECT_SOURCE_DIR}/firmware)
set_tests_properties(firmware_rules_catch_violations PROPERTIES LABELS unit)
