# CANopen protocol and SocketCAN backend tests (docs/can.md).
walkreach_test(cia402_test unit SOURCES cia402_test.cpp LIBS wr_canopen)
walkreach_test(canopen_frames_test unit SOURCES frames_test.cpp LIBS wr_canopen)
