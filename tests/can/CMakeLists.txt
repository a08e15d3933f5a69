# CANopen protocol and SocketCAN backend tests (docs/can.md).
walkreach_test(cia402_test unit SOURCES cia402_test.cpp LIBS wr_canopen)
walkreach_test(canopen_frames_test unit SOURCES frames_test.cpp LIBS wr_canopen)
walkreach_test(sdo_server_test unit SOURCES sdo_server_test.cpp LIBS wr_canopen)
walkreach_test(controller_node_test unit SOURCES controller_node_test.cpp LIBS wr_canopen)
walkreach_test(ed25519_vector_test unit SOURCES ed25519_vector_test.cpp LIBS wr_canopen)

# walkreach-controller's --public-key loading (firmware/app/slot_files.cpp), every build.
find_package(Threads REQUIRED)
walkreach_test(public_key_test unit SOURCES public_key_test.cpp ${PROJECT_SOURCE_DIR}/firmware/app/slot_files.cpp
               LIBS wr_canopen Threads::Threads)

# Tests against libsodium (the host's signing library, and the reference for the
# verifier's verdicts). Required on the host: the cross-check must never drop out
# silently. Cross builds have no libsodium for the target: skipped, said so; there
# ed25519_vector_test (RFC 8032, FIPS 180-4, the refusals) runs under the emulator.
if(CMAKE_CROSSCOMPILING)
  message(STATUS "tests/can: cross build: ed25519_test, table_slots_test and program_dictionary_test (libsodium) skipped; "
                 "ed25519_vector_test and public_key_test run")
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
  walkreach_test(ed25519_test unit SOURCES ed25519_test.cpp LIBS wr_canopen PkgConfig::SODIUM)
  walkreach_test(table_slots_test unit SOURCES table_slots_test.cpp LIBS wr_canopen PkgConfig::SODIUM)
  walkreach_test(program_dictionary_test unit SOURCES program_dictionary_test.cpp LIBS wr_canopen PkgConfig::SODIUM)
endif()
walkreach_test(dbc_test unit SOURCES dbc_test.cpp LIBS wr_canopen)
target_compile_definitions(dbc_test PRIVATE WALKREACH_DBC_DIR="${PROJECT_SOURCE_DIR}/docs")
if(NOT WALKREACH_SANITIZE)
  walkreach_test(can_alloc_test unit SOURCES can_alloc_test.cpp
                 LIBS wr_canopen wr_heap_counter)
endif()

# The binary itself: --public-key with 64 zero digits (a point of order 4) exits 2 with
# the reason, before any backend starts.
if(TARGET walkreach-controller AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME controller_refuses_small_order_key
           COMMAND sh -c "out=$(\"$0\" --hal socketcan --public-key 0000000000000000000000000000000000000000000000000000000000000000 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'refused: small_order'"
                   $<TARGET_FILE:walkreach-controller>)
  set_tests_properties(controller_refuses_small_order_key PROPERTIES LABELS unit TIMEOUT 60)
  # An option that does not apply to the chosen backend is refused, not ignored.
  add_test(NAME controller_refuses_options_that_do_not_apply
           COMMAND sh -c "out=$(\"$0\" --hal mock --public-key zz 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q -- '--public-key: applies to --hal socketcan only' || exit 1; out=$(\"$0\" --hal mock --seconds 1x 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q -- '--seconds: not a finite number'"
                   $<TARGET_FILE:walkreach-controller>)
  set_tests_properties(controller_refuses_options_that_do_not_apply PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The virtual drives' options (hal/linux ArgList): defaults parse, bad options refused.
if(TARGET walkreach-virtual-robot AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME virtual_robot_options_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/virtual_robot_options_test.sh $<TARGET_FILE:walkreach-virtual-robot>)
  set_tests_properties(virtual_robot_options_test PROPERTIES LABELS unit TIMEOUT 60)
endif()
