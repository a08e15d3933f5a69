#!/usr/bin/env bash
# Runs inside User-Mode Linux (toolchain/uml-vcan.sh): the test binary (aarch64 under
# qemu-aarch64 in the aarch64 build) sends 0x321 on vcan0, candump must see it; cansend
# answers 0x322, the binary must receive it.
#   smoke.sh BINARY [EMULATOR ARGS...]
set -u
binary=$1; shift
emulator=("$@")
dump=$(mktemp)
candump -n 1 -L vcan0,321:7FF > "$dump" &
dump_pid=$!
sleep 0.2
# The reply goes out once candump has seen 0x321, i.e. once the binary's socket is bound and
# it is waiting: a fixed delay raced a binary that qemu on a loaded host had not started yet.
( for _ in $(seq 1 300); do grep -q '321#' "$dump" && break; sleep 0.05; done; cansend vcan0 322#CAFEF00D ) &
"${emulator[@]}" "$binary" vcan0
binary_status=$?
wait
echo "candump saw: $(cat "$dump")"
file "$binary" 2>/dev/null | cut -d, -f1-2
grep -q 'vcan0 321#0102030405060708' "$dump" || { echo "FAIL: candump did not see the frame"; exit 1; }
[ $binary_status -eq 0 ] || { echo "FAIL: test binary exit $binary_status"; exit 1; }
echo "PASS: vcan smoke test"
