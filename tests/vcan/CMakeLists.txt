# SocketCAN tests run inside User-Mode Linux (toolchain/uml-vcan.sh), label vcan.
