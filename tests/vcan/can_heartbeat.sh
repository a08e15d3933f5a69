#!/usr/bin/env bash
# Drive failures, inside User-Mode Linux (--links 5): walkreach-sim silences drive 13
# (CHEST_JOINT0) after 3 s; the controller must detect the lost heartbeat and make a
# controlled stop of the whole robot: STATUS state stopped, fault heartbeat_lost, node 13,
# every other joint held where it was. A second run makes drive 20 (RARM_JOINT3) fault
# with an EMCY: fault drive_fault, node 20. The resume command (0x310 03 00) then resets the
# drive fault and clears the stop; with a drive still silent it is refused.
#   can_heartbeat.sh CONTROLLER SIM [CONTROLLER EMULATOR ARGS...]
#   (the emulator runs the controller only: SIM and the test tools are host binaries)
set -u
ctrl=$1 sim=$2
shift 2
emu=("$@")
here=$(cd "$(dirname "$0")" && pwd)
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/can_heartbeat.XXXXXX)
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
fail() { echo "FAIL: $*"; for f in "$work"/*.out; do echo "--- $f"; cat "$f"; done; exit 1; }

run_case() {  # name sim-args...
  local name=$1; shift
  candump -L vcan4,190:7FF > "$work/$name.node.log" &
  local dump_pid=$!
  "$sim" --rt-priority 40 --report "$work/$name.sim.json" "$@" > "$work/$name.sim.out" 2>&1 &
  local sim_pid=$!
  sleep 0.5
  "${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 1000 --seconds 12 \
    > "$work/$name.ctrl.out" 2>&1 &
  local ctrl_pid=$!
  for _ in $(seq 1 150); do grep -q "backend socketcan" "$work/$name.ctrl.out" && break; sleep 0.1; done
  # resume once the stop was reported (fault injected 3 s after NMT start)
  for _ in $(seq 1 200); do grep -q "controlled stop" "$work/$name.ctrl.out" && break; sleep 0.1; done
  sleep 1
  cansend vcan4 310#0300
  echo "resume sent" >> "$work/$name.ctrl.marks"
  wait $ctrl_pid
  sleep 0.3
  kill -TERM $sim_pid; wait $sim_pid
  kill $dump_pid 2>/dev/null; wait $dump_pid 2>/dev/null
  echo "--- $name"; cat "$work/$name.sim.out" "$work/$name.ctrl.out"
}
run_case silent --silence-node 13 --at 3
run_case emcy --fault-node 20 --at 3
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_heartbeat.py" "$work" || fail "checks"
echo "PASS: CAN heartbeat loss and EMCY"
