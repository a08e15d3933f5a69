# Dense QP solver: KKT conditions checked by independent code.
walkreach_test(dense_qp_test unit SOURCES dense_qp_test.cpp LIBS wr_qp)
target_compile_options(dense_qp_test PRIVATE $<$<CONFIG:Debug>:-O1>)  # fast under debug-asan
