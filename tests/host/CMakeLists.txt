# The host tools' file writers (host/common): CSV round trip, JSON null for non-finite.
if(TARGET wr_host_common)
  walkreach_test(host_files_test unit SOURCES host_files_test.cpp LIBS wr_host_common)
endif()
