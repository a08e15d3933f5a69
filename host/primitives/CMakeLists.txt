# Primitive training (host) and the train / plan commands (docs/primitives.md).
find_library(WALKREACH_LIBSVM svm REQUIRED)
# demixing.cpp: preprocessing (Sec. 3.2), anechoic demixing, PCA; table_fitting.cpp: the
# SVR source maps, LWLR memories, pelvis profiles and planner regression, and the table.
add_library(wr_host_primitives STATIC demixing.cpp table_fitting.cpp model_check.cpp)
target_link_libraries(wr_host_primitives PUBLIC wr_host_demos wr_host_common wr_planner wr_primitives wr_model walkreach_host_flags Eigen3::Eigen
  PRIVATE ${WALKREACH_LIBSVM})
target_sources(walkreach PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/commands.cpp)
target_link_libraries(walkreach PRIVATE wr_host_primitives)
target_compile_definitions(walkreach PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
