# Generic fixed-size dense QP solver (header template + one explicit instantiation).
walkreach_firmware_library(wr_qp dense_qp.cpp)
