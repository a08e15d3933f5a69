# Step planner (paper Sec. 3.3.2; docs/planner.md). Bound from a primitive table's planner
# section through the PrimitiveModel; its output types (plan.hpp) are header-only, so the
# synthesis in wr_primitives consumes a plan without linking the planner.
walkreach_firmware_library(wr_planner planner.cpp)
target_link_libraries(wr_planner PUBLIC wr_primitives wr_common)
