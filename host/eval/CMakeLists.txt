# The paper's evaluation (docs/eval.md): the training loop of Sec. 4.3 (`walkreach
# train-loop`) and the side-by-side evaluation (`walkreach eval`), both running the
# simulations as separate `walkreach sim` processes.
add_library(wr_host_eval STATIC train_loop.cpp eval.cpp)
target_link_libraries(wr_host_eval PUBLIC wr_host_primitives wr_host_demos wr_host_common wr_sim walkreach_host_flags)
target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/eval_commands.cpp)
target_link_libraries(walkreach PRIVATE wr_host_eval)
