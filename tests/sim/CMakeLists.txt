# Simulator tests (docs/sim.md). Label sim: closed-loop runs; unit: fast checks.
if(WALKREACH_HOST_TOOLS)
  walkreach_test(sim_standing_test sim SOURCES sim_standing_test.cpp LIBS wr_sim)
endif()
