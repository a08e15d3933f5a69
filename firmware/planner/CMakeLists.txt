# Step planner (paper Sec. 3.3.2; docs/planner.md). It depends on nothing of
# firmware/primitives: it binds a planner section handed over by
# primitives::load_planner_model, and its output types (plan.hpp) are what the synthesis
# consumes.
walkreach_firmware_library(wr_planner planner.cpp)
target_link_libraries(wr_planner PUBLIC wr_common)
