# The paper's evaluation end to end (docs/eval.md "Tests"): label sim.
if(WALKREACH_HOST_TOOLS AND NOT WALKREACH_SANITIZE)
  add_test(NAME eval_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_test.sh $<TARGET_FILE:walkreach>
           ${PROJECT_SOURCE_DIR}/sim/robot/hrp2.urdf ${CMAKE_CURRENT_BINARY_DIR}/eval_test)
  set_tests_properties(eval_test PROPERTIES LABELS sim TIMEOUT 1200)
endif()
