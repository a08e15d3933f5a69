# CANopen protocol code (pure): frame codecs, CiA 402 state machine, NMT/heartbeat/EMCY,
# SDO server, A/B table slots, Ed25519 verification. docs/can.md.
walkreach_firmware_library(wr_canopen
  cia402.cpp nmt.cpp drive_pdo.cpp sensor_pdo.cpp node_frames.cpp bus_load.cpp controller_node.cpp
  sha512.cpp ed25519.cpp sdo_server.cpp sdo_client.cpp table_slots.cpp program_dictionary.cpp)
target_link_libraries(wr_canopen PUBLIC wr_common wr_tables)
