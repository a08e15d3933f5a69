# Learned primitives: table binding and online synthesis (docs/primitives.md). The synthesis
# consumes a step plan of firmware/planner (header-only types, firmware/planner/plan.hpp).
walkreach_firmware_library(wr_primitives primitive_model.cpp synthesis.cpp)
target_link_libraries(wr_primitives PUBLIC wr_tables)
