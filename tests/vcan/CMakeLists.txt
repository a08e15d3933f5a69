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

# ---- CAN node and CiA 402 drives (docs/can.md) -------------------------------------------
# Cross builds: the controller under qemu-aarch64 inside UML is functionally right (drives
# enabled, nothing lost, no fault) but needs ~150 ms per tick (every system call crosses
# qemu and UML's ptrace), so the period cannot be kept: opt in with WALKREACH_VCAN_QEMU_CAN.
option(WALKREACH_VCAN_QEMU_CAN "Run the CAN vcan tests under qemu in cross builds" OFF)
if(CMAKE_CROSSCOMPILING AND NOT WALKREACH_VCAN_QEMU_CAN)
  set(walkreach_can_vcan OFF)
else()
  set(walkreach_can_vcan ON)
endif()
if(walkreach_can_vcan AND TARGET walkreach-controller AND TARGET walkreach-sim)
  add_executable(can_flood can_flood.cpp)
  target_link_libraries(can_flood PRIVATE wr_hal_socketcan)
  if(TARGET walkreach)
    set(walkreach_can_cli $<TARGET_FILE:walkreach>)
  else()
    set(walkreach_can_cli -)
  endif()
  add_test(NAME vcan_can_closed_loop
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 240 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_closed_loop.sh $<TARGET_FILE:walkreach-controller>
            $<TARGET_FILE:walkreach-sim> $<TARGET_FILE:can_flood> ${walkreach_can_cli} ${walkreach_vcan_emulator})
  set_tests_properties(vcan_can_closed_loop PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK uml)
endif()
# Flashing needs the host CLI (it signs with libsodium): the host build's own, or in a cross
# build the host build's walkreach if it exists (toolchain/run-tests.sh builds host first).
if(TARGET walkreach)
  set(walkreach_flash_cli $<TARGET_FILE:walkreach>)
else()
  find_program(WALKREACH_HOST_CLI walkreach PATHS ${PROJECT_SOURCE_DIR}/build/host/host NO_DEFAULT_PATH)
  set(walkreach_flash_cli ${WALKREACH_HOST_CLI})
endif()
if(walkreach_can_vcan AND TARGET walkreach-controller AND TARGET walkreach-sim AND walkreach_flash_cli)
  add_test(NAME vcan_can_flash
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 300 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_flash.sh $<TARGET_FILE:walkreach-controller>
            $<TARGET_FILE:walkreach-sim> ${walkreach_flash_cli} ${walkreach_vcan_emulator})
  set_tests_properties(vcan_can_flash PROPERTIES LABELS vcan TIMEOUT 360 RESOURCE_LOCK uml)
endif()
if(walkreach_can_vcan AND TARGET walkreach-controller AND TARGET walkreach-sim)
  add_test(NAME vcan_can_heartbeat
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 240 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_heartbeat.sh $<TARGET_FILE:walkreach-controller>
            $<TARGET_FILE:walkreach-sim> ${walkreach_vcan_emulator})
  set_tests_properties(vcan_can_heartbeat PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK uml)
endif()
# The firmware over CAN with the ODE-simulated robot behind the drives (walkreach-sim
# --robot ode, host builds only: the aarch64 walkreach-sim has the servo model only).
if(walkreach_can_vcan AND TARGET walkreach-controller AND TARGET walkreach-sim AND WALKREACH_HOST_TOOLS
   AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME vcan_can_ode_closed_loop
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 180 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_ode_closed_loop.sh $<TARGET_FILE:walkreach-controller>
            $<TARGET_FILE:walkreach-sim>)
  set_tests_properties(vcan_can_ode_closed_loop PROPERTIES LABELS vcan TIMEOUT 240 RESOURCE_LOCK uml)
endif()
