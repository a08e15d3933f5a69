# SocketCAN tests run inside User-Mode Linux (toolchain/uml-vcan.sh), label vcan. In the
# aarch64 build the test binaries run under qemu-aarch64 inside UML.
add_executable(can_smoke can_smoke.cpp)
set(walkreach_vcan_harness ${PROJECT_SOURCE_DIR}/toolchain/uml-vcan.sh)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(walkreach_vcan_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
else()
  set(walkreach_vcan_emulator "")
endif()
add_test(NAME vcan_smoke
  COMMAND ${walkreach_vcan_harness} --links 1 --timeout 120 --
          ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:can_smoke> ${walkreach_vcan_emulator})
set_tests_properties(vcan_smoke PROPERTIES LABELS vcan TIMEOUT 180 RESOURCE_LOCK uml)
# Further vcan tests (CAN node, virtual drives): appended below.
