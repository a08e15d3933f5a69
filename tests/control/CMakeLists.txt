# Controller tests (docs/control.md). The closed loop in simulation: tests/sim/walk_cli_test.sh.
walkreach_test(walking_state_test unit SOURCES walking_state_test.cpp LIBS wr_control)
