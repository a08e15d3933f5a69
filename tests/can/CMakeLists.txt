# CANopen protocol and SocketCAN backend tests (docs/can.md).
walkreach_test(cia402_test unit SOURCES cia402_test.cpp LIBS wr_canopen)
walkreach_test(canopen_frames_test unit SOURCES frames_test.cpp LIBS wr_canopen)
walkreach_test(sdo_server_test unit SOURCES sdo_server_test.cpp LIBS wr_canopen)
walkreach_test(controller_node_test unit SOURCES controller_node_test.cpp LIBS wr_canopen)
walkreach_test(ed25519_vector_test unit SOURCES ed25519_vector_test.cpp LIBS wr_canopen)

# Tests that sign with libsodium (the host's signing library): host builds only.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND AND NOT CMAKE_CROSSCOMPILING)
  pkg_check_modules(SODIUM QUIET IMPORTED_TARGET libsodium)
endif()
if(SODIUM_FOUND)
  walkreach_test(ed25519_test unit SOURCES ed25519_test.cpp LIBS wr_canopen PkgConfig::SODIUM)
  walkreach_test(table_slots_test unit SOURCES table_slots_test.cpp LIBS wr_canopen PkgConfig::SODIUM)
endif()
walkreach_test(dbc_test unit SOURCES dbc_test.cpp LIBS wr_canopen)
target_compile_definitions(dbc_test PRIVATE WALKREACH_DBC_DIR="${PROJECT_SOURCE_DIR}/docs")
if(NOT WALKREACH_SANITIZE)
  walkreach_test(can_alloc_test unit SOURCES can_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/unit/alloc_heap_counter.cpp
                 LIBS wr_canopen)
endif()
