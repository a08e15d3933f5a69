# Generic fixed-size dense QP solver (header template + one explicit instantiation).
walkreach_firmware_library(wr_qp dense_qp.cpp)
# Debug (the debug-asan preset): -O1 keeps asserts and sanitizers but inlines Eigen, so the
# unit tests stay fast (-O0 Eigen is about 10x slower).
target_compile_options(wr_qp PRIVATE $<$<CONFIG:Debug>:-O1>)
