# CAN protocol fuzz targets (docs/can.md): every frame decoder and the controller node,
# the SDO server with the A/B table slots.
walkreach_fuzz_target(fuzz_can_frames ${CMAKE_CURRENT_LIST_DIR}/fuzz_can_frames.cpp LIBS wr_canopen)
walkreach_fuzz_target(fuzz_sdo_server ${CMAKE_CURRENT_LIST_DIR}/fuzz_sdo_server.cpp LIBS wr_canopen)
# The firmware libraries have no RTTI: UBSan's vptr check would need their typeinfo.
target_compile_options(fuzz_can_frames PRIVATE -fno-sanitize=vptr)
target_compile_options(fuzz_sdo_server PRIVATE -fno-sanitize=vptr)
