# SocketCAN tests run inside User-Mode Linux (toolchain/uml-vcan.sh), label vcan. In the
# aarch64 build the test binaries run under qemu-aarch64 inside UML.
add_executable(can_smoke can_smoke.cpp)
target_compile_options(can_smoke PRIVATE ${WALKREACH_UNUSED_RESULT_ERROR})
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
# Cross builds run the aarch64 controller under qemu-aarch64 inside UML, against the host
# build's walkreach-virtual-robot and can_flood: the virtual drives and the flood stand in for the
# robot's hardware and the test bench, so they run natively and leave the guest's one CPU
# to the firmware under test. The host CLI (`walkreach goal`, `walkreach flash`; it signs
# with libsodium) is this build's, or in a cross build the host build's.
# toolchain/run-tests.sh builds host first.
if(CMAKE_CROSSCOMPILING)
  find_program(WALKREACH_HOST_SIM walkreach-virtual-robot PATHS ${PROJECT_SOURCE_DIR}/build/host/sim/virtual_robot
               NO_DEFAULT_PATH)
  find_program(WALKREACH_HOST_FLOOD can_flood PATHS ${PROJECT_SOURCE_DIR}/build/host/tests/vcan NO_DEFAULT_PATH)
  find_program(WALKREACH_HOST_CLI walkreach PATHS ${PROJECT_SOURCE_DIR}/build/host/host NO_DEFAULT_PATH)
  set(walkreach_vcan_sim ${WALKREACH_HOST_SIM})
  set(walkreach_vcan_flood ${WALKREACH_HOST_FLOOD})
  set(walkreach_host_cli ${WALKREACH_HOST_CLI})
  if(NOT WALKREACH_HOST_SIM OR NOT WALKREACH_HOST_FLOOD)
    message(STATUS "walkreach: CAN vcan tests need the host build's walkreach-virtual-robot and can_flood (build host first)")
  endif()
else()
  if(TARGET wr_hal_socketcan)
    add_executable(can_flood can_flood.cpp)
    target_link_libraries(can_flood PRIVATE wr_hal_socketcan)
    target_compile_options(can_flood PRIVATE ${WALKREACH_UNUSED_RESULT_ERROR})
    set(walkreach_vcan_flood $<TARGET_FILE:can_flood>)
  endif()
  if(TARGET walkreach-virtual-robot)
    set(walkreach_vcan_sim $<TARGET_FILE:walkreach-virtual-robot>)
  endif()
  if(TARGET walkreach)
    set(walkreach_host_cli $<TARGET_FILE:walkreach>)
  endif()
endif()

if(walkreach_vcan_sim AND walkreach_vcan_flood AND TARGET walkreach-controller)
  set(walkreach_ctrl $<TARGET_FILE:walkreach-controller>)
  if(walkreach_host_cli)
    set(walkreach_can_cli ${walkreach_host_cli})
  else()
    set(walkreach_can_cli -)
  endif()
  add_test(NAME vcan_can_closed_loop
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 240 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_closed_loop.sh ${walkreach_ctrl}
            ${walkreach_vcan_sim} ${walkreach_vcan_flood} ${walkreach_can_cli} ${walkreach_vcan_emulator})
  set_tests_properties(vcan_can_closed_loop PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK uml)
  if(walkreach_host_cli)
    # with the ODE robot behind the drives an emulated controller's run takes 140 s (2026-12-22)
    add_test(NAME vcan_can_flash
      COMMAND ${walkreach_vcan_harness} --links 5 --timeout 420 --
              ${CMAKE_CURRENT_SOURCE_DIR}/can_flash.sh ${walkreach_ctrl}
              ${walkreach_vcan_sim} ${walkreach_host_cli} ${walkreach_vcan_emulator})
    set_tests_properties(vcan_can_flash PROPERTIES LABELS vcan TIMEOUT 480 RESOURCE_LOCK uml)
  endif()
  # Three runs of the controller (silent drive, EMCY, stalled controller): under qemu on a
  # loaded host a run takes up to 90 s.
  add_test(NAME vcan_can_heartbeat
    COMMAND ${walkreach_vcan_harness} --links 5 --timeout 360 --
            ${CMAKE_CURRENT_SOURCE_DIR}/can_heartbeat.sh ${walkreach_ctrl}
            ${walkreach_vcan_sim} ${walkreach_vcan_emulator})
  set_tests_properties(vcan_can_heartbeat PROPERTIES LABELS vcan TIMEOUT 420 RESOURCE_LOCK uml)
  if(WALKREACH_HOST_TOOLS OR CMAKE_CROSSCOMPILING)
    # The user's story: flash a trained table, a goal by cansend, a re-plan by walkreach goal,
    # a bad goal; the walk judged on the simulation's report (docs/can.md "The walk over CAN").
    # Native builds only: behind qemu the walk and the reach are not yet reliable (docs/can.md "Tests").
    if(walkreach_host_cli AND NOT CMAKE_CROSSCOMPILING)
      add_test(NAME vcan_can_story
        COMMAND ${walkreach_vcan_harness} --links 5 --timeout 400 --
                ${CMAKE_CURRENT_SOURCE_DIR}/can_story.sh ${walkreach_ctrl}
                ${walkreach_vcan_sim} ${walkreach_host_cli} ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf
                ${walkreach_vcan_emulator})
      # The run's record stays in the build tree: the candump log, its decoded form and plot
      # (replay.out, replay.csv, replay.png), the reports and the truth log.
      set_tests_properties(vcan_can_story PROPERTIES LABELS vcan TIMEOUT 480 RESOURCE_LOCK uml
                           ENVIRONMENT WALKREACH_STORY_DIR=${CMAKE_CURRENT_BINARY_DIR}/story)
      # The soak: goal after goal over vcan for WALKREACH_SOAK_MINUTES (30), label bench only
      # (not in CI: `ctest -L bench -R vcan_can_soak`); its record stays in the build tree.
      set(WALKREACH_SOAK_MINUTES 30 CACHE STRING "minutes of the vcan soak (vcan_can_soak, label bench)")
      math(EXPR soak_timeout "${WALKREACH_SOAK_MINUTES} * 60 + 600")
      add_test(NAME vcan_can_soak
        COMMAND ${walkreach_vcan_harness} --links 5 --timeout ${soak_timeout} --
                ${CMAKE_CURRENT_SOURCE_DIR}/can_soak.sh ${walkreach_ctrl}
                ${walkreach_vcan_sim} ${walkreach_host_cli} ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf
                ${WALKREACH_SOAK_MINUTES} ${walkreach_vcan_emulator})
      math(EXPR soak_ctest_timeout "${soak_timeout} + 120")
      set_tests_properties(vcan_can_soak PROPERTIES LABELS bench TIMEOUT ${soak_ctest_timeout} RESOURCE_LOCK uml
                           ENVIRONMENT WALKREACH_SOAK_DIR=${CMAKE_CURRENT_BINARY_DIR}/soak)
    endif()
  endif()
endif()
