# The host tools' file writers (host/common): CSV round trip, JSON null for non-finite.
if(TARGET wr_host_common)
  walkreach_test(host_files_test unit SOURCES host_files_test.cpp LIBS wr_host_common)
endif()
# The command line (CLI11): --help of every command, and every kind of refusal.
if(TARGET walkreach)
  add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:walkreach>
                                 ${CMAKE_CURRENT_BINARY_DIR}/cli_test)
  set_tests_properties(cli_test PROPERTIES LABELS unit)
endif()
