# Walking pattern generator: scenarios checked by independent geometry and KKT code.
walkreach_test(wpg_test unit SOURCES wpg_test.cpp LIBS wr_wpg)
