# Learned primitives: table binding and online synthesis (docs/primitives.md). The synthesis
# consumes a step plan of firmware/planner (plan.hpp), and the table's planner section is
# handed to the planner (primitives::load_planner_model).
walkreach_firmware_library(wr_primitives primitive_model.cpp synthesis.cpp)
target_link_libraries(wr_primitives PUBLIC wr_tables wr_planner)
