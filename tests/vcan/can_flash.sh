#!/usr/bin/env bash
# Table flashing over CAN, inside User-Mode Linux (--links 5): with the robot standing
# (controller + walkreach-virtual-robot), `walkreach flash` downloads signed tables by SDO block
# transfer into the inactive A/B slot. Checks: two good tables become active (A then B);
# a flash cut off halfway, a flipped byte, a wrong signature and a table for another model
# are refused with the reason while the old table stays active; a model table (program 2)
# the firmware's model loader refuses is refused before its swap; after a restart the last
# activated table is active again; the robot never stopped and no frame was lost.
# Throwaway keys are generated here (walkreach keygen); nothing secret is committed.
#   can_flash.sh CONTROLLER SIM CLI [CONTROLLER EMULATOR ARGS...]
#   (the emulator runs the controller only: SIM and the test tools are host binaries)
set -u
ctrl=$1 sim=$2 cli=$3
shift 3
emu=("$@")
# an emulated controller: its timing is reported, not judged (can_check_*.py)
if [ ${#emu[@]} -gt 0 ]; then export WALKREACH_VCAN_EMULATED=1; fi
here=$(cd "$(dirname "$0")" && pwd)
# Work files and the host CLI in the guest's tmpfs: UML's kernel is not preemptive, and
# every hostfs access (a log line, an exec) holds the one virtual CPU from the RT tasks.
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/can_flash.XXXXXX)
state=$(mktemp -d /tmp/can_flash_state.XXXXXX)  # on hostfs: real fsync and rename
cp "$cli" "$work/walkreach" && cli="$work/walkreach"
model=a1b2c3d4e5f60718
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
ctrl_pid=
# On a failure the controller is stopped first, so that its summary (node-bus frames
# received and dropped, tick periods) is in the output.
fail() {
  echo "FAIL: $*"
  if [ -n "$ctrl_pid" ] && kill -TERM "$ctrl_pid" 2>/dev/null; then wait "$ctrl_pid" 2>/dev/null; fi
  for f in "$work"/ctrl*.out "$work/sim.out"; do echo "--- $f"; cat "$f"; done
  exit 1
}

"$cli" keygen --out "$work/test" > /dev/null || fail "keygen"
"$cli" keygen --out "$work/other" > /dev/null || fail "keygen"
"$cli" can test-table --model-hash $model --bytes 20000 --label v1 --out "$work/v1.tbl" || fail "table"
"$cli" can test-table --model-hash $model --bytes 100000 --label v2 --out "$work/v2.tbl" || fail "table"
"$cli" can test-table --model-hash 0123456789abcdef --bytes 20000 --label other-model --out "$work/other.tbl" || fail "table"
"$cli" can test-table --model-hash $model --bytes 20000 --kind model --label filler-model --out "$work/model.tbl" || fail "table"

# SDO timeouts: the host tool (normal priority) shares UML's one CPU with the FIFO
# controller and drives, which on a loaded host can fill that CPU: the tool was starved past
# the default 1 s server timeout in mid-transfer while the controller's ticks ran on time
# (docs/can.md "Flashing a table"). A separate computer on the bus is not starved by the
# robot, so the tests give the server 5 s and the tool 10 s; the 1 s default is tested in
# sdo_server_test.
start_controller() {  # $1: output file
  "${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 1000 --sdo-timeout-ms 5000 \
    --state-dir "$state" --public-key "$work/test.pub" \
    --model-hash $model > "$1" 2>&1 &
  ctrl_pid=$!
  for _ in $(seq 1 150); do grep -q "backend socketcan" "$1" && return 0; sleep 0.1; done
  fail "controller did not start"
}

candump -L vcan4,190:7FF,490:7FF > "$work/node.log" &
dump_pid=$!
"$sim" --rt-priority 40 --report "$work/sim.json" > "$work/sim.out" 2>&1 &
sim_pid=$!
sleep 0.5
start_controller "$work/ctrl1.out"
sleep 0.5

flash() {  # expected-exit args...
  local expected=$1; shift
  "$cli" flash --bus vcan4 --key "$work/test.key" --no-progress --timeout 10 "$@" > "$work/flash.out" 2>&1
  local rc=$?
  cat "$work/flash.out"
  [ $rc -eq "$expected" ] || fail "walkreach flash $* exit $rc, expected $expected"
}
flash 0 "$work/v1.tbl"
grep -q "activated in slot A" "$work/flash.out" || fail "v1 not in slot A"
flash 0 "$work/v2.tbl"
grep -q "activated in slot B" "$work/flash.out" || fail "v2 not in slot B"
# progress display (stderr) on one run
"$cli" flash --bus vcan4 --key "$work/test.key" --cut-after 300 "$work/v2.tbl" > "$work/cut.out" 2> "$work/progress.err"
[ $? -eq 3 ] || fail "cut flash did not stop"
tr '\r' '\n' < "$work/progress.err" | tail -n 2
sleep 5.5   # the controller's SDO timeout (5 s here) aborts the half transfer
flash 1 --flip-byte 300 "$work/v1.tbl"
grep -q "table_invalid (table status crc_mismatch)" "$work/flash.out" || fail "flipped byte not reported as crc_mismatch"
"$cli" flash --bus vcan4 --key "$work/other.key" --no-progress --timeout 10 "$work/v1.tbl" > "$work/flash.out" 2>&1
[ $? -eq 1 ] || fail "wrong signature accepted"
cat "$work/flash.out"
grep -q "signature_invalid" "$work/flash.out" || fail "wrong signature not reported"
flash 1 "$work/other.tbl"
grep -q "model_mismatch" "$work/flash.out" || fail "other model not reported"
# a model table (program 2) whose content the model loader refuses: refused before the swap
flash 1 "$work/model.tbl"
grep -q "refused by the controller: content_refused" "$work/flash.out" || fail "unloadable model table not refused"
# The monitor shows the table frames it sees in its window; on a loaded host under UML a
# window can pass before the next status frame arrives, so it looks again (up to 5 windows):
# the check is what the monitor shows, not how fast the emulation runs.
for attempt in 1 2 3 4 5; do
  "$cli" monitor --bus vcan4 --seconds 1.2 --plain > "$work/monitor.out"
  grep -q "table       active  slot B  generation 2" "$work/monitor.out" && break
done
grep "table " "$work/monitor.out" | tail -n 1
grep -q "table       active  slot B  generation 2" "$work/monitor.out" || fail "monitor does not show slot B generation 2 (5 windows of 1.2 s)"

kill -TERM $ctrl_pid; wait $ctrl_pid
# Restart: the last activated table (v2, slot B) must be active again.
start_controller "$work/ctrl2.out"
sleep 1
kill -TERM $ctrl_pid; wait $ctrl_pid
sleep 0.3
kill -TERM $sim_pid; wait $sim_pid
kill $dump_pid 2>/dev/null; wait $dump_pid 2>/dev/null
echo "--- first run"; cat "$work/ctrl1.out"
echo "--- after restart"; cat "$work/ctrl2.out"
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_flash.py" "$work" || fail "checks"
echo "PASS: CAN flash"
