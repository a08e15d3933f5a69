walkreach_firmware_library(wr_control controller.cpp goal_check.cpp naive_player.cpp posture_interpolator.cpp walking.cpp)
target_link_libraries(wr_control PUBLIC wr_common wr_model wr_planner wr_primitives wr_wpg wr_ik wr_filter)
