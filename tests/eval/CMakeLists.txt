# The paper's evaluation end to end (docs/eval.md "Tests"): label sim.
if(WALKREACH_HOST_TOOLS AND NOT WALKREACH_SANITIZE)
  add_test(NAME eval_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_test.sh $<TARGET_FILE:walkreach>
           ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf ${CMAKE_CURRENT_BINARY_DIR}/eval_test)
  # it runs two simulations at once: PROCESSORS 2 keeps ctest -j2 from running another test
  # beside it (the vcan tests in User-Mode Linux miss their 5 ms ticks on an overloaded host)
  set_tests_properties(eval_test PROPERTIES LABELS sim TIMEOUT 1200 PROCESSORS 2)
endif()
