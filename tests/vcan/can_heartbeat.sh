#!/usr/bin/env bash
# Drive supervision, inside User-Mode Linux (--links 5). Three runs of the controller against
# walkreach-virtual-robot:
#   silent  drive 13 (CHEST_JOINT0) goes silent 3 s after NMT start: the controller must
#           report heartbeat_lost for node 13 (and no other node) and make a controlled stop
#           of the whole robot, every other joint held; resume (0x310 03 00) is refused while
#           the drive is silent.
#   emcy    drive 20 (RARM_JOINT3) faults with an EMCY: drive_fault, node 20; resume resets
#           the drive fault and clears the stop.
#   stall   no fault: the controller process is stopped (SIGSTOP) for twice the heartbeat
#           consumer time while the drives go on; their heartbeats wait in the socket queue,
#           and after SIGCONT the controller must find them there: no stop.
# Independent evidence from the drive buses (candump): node 13's heartbeats end before the
# stop, node 20's EMCY precedes it.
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
timeout_ms=1000

run_case() {  # name controller-seconds drive-bus-candump-filter sim-args...
  local name=$1 seconds=$2 evidence=$3; shift 3
  candump -L -r 1048576 vcan4,190:7FF > "$work/$name.node.log" &
  local dump_pid=$!
  candump -L -r 1048576 $evidence > "$work/$name.drives.log" &
  local drives_pid=$!
  "$sim" --rt-priority 40 --report "$work/$name.sim.json" "$@" > "$work/$name.sim.out" 2>&1 &
  local sim_pid=$!
  sleep 0.5
  "${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms $timeout_ms --seconds $seconds \
    > "$work/$name.ctrl.out" 2>&1 &
  local ctrl_pid=$!
  for _ in $(seq 1 150); do grep -q "backend socketcan" "$work/$name.ctrl.out" && break; sleep 0.1; done
  if [ "$name" = stall ]; then
    # Stopped while it ticks: once its first STATUS frame is on the bus (on a loaded host
    # the start-up, drive boot and SDO configuration, took longer than a fixed 1 s, and a
    # stop that fell into it tested nothing), then 0.5 s more. candump -n 1 exits on that
    # frame (the logging candump's file is block-buffered and cannot be polled).
    timeout 30 candump -n 1 vcan4,190:7FF > /dev/null || fail "stall: no STATUS frame within 30 s"
    sleep 0.5
    kill -STOP $ctrl_pid
    sleep $(( 2 * timeout_ms / 1000 ))
    kill -CONT $ctrl_pid
    echo "stopped for $(( 2 * timeout_ms )) ms" >> "$work/$name.ctrl.marks"
  else
    # resume once the stop was reported (fault injected 3 s after NMT start); the marks
    # carry the guest's clock, the clock of the candump stamps, so the check can tell when
    # the resume went out against the controller's STATUS frames
    for _ in $(seq 1 200); do grep -q "controlled stop" "$work/$name.ctrl.out" && break; sleep 0.1; done
    echo "stop seen $(date +%s.%N)" >> "$work/$name.ctrl.marks"
    sleep 1
    cansend vcan4 310#0300 || fail "$name: cansend of the resume"
    echo "resume sent $(date +%s.%N)" >> "$work/$name.ctrl.marks"
  fi
  wait $ctrl_pid
  sleep 0.3
  kill -TERM $sim_pid; wait $sim_pid
  kill $dump_pid $drives_pid 2>/dev/null; wait $dump_pid $drives_pid 2>/dev/null
  echo "--- $name"; cat "$work/$name.sim.out" "$work/$name.ctrl.out"
}
run_case silent 20 vcan0,70D:7FF --silence-node 13 --silence-at 3    # evidence: node 13's heartbeat
run_case emcy 20 vcan2,094:7FF --fault-node 20 --fault-at 3         # node 20's EMCY
# 12 s: behind an emulator the FIFO controller takes nearly all of UML's CPU and the bench
# waits its turn; with 6 s the bench's stop came after the run had ended once (aarch64 CI,
# 2026-12-25: the longest STATUS gap 115 ms, nothing stopped)
run_case stall 12 vcan0,701:7FF                                # node 1's heartbeat
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_heartbeat.py" "$work" $timeout_ms "$(cd "$here/../.." && pwd)" || fail "checks"
echo "PASS: CAN heartbeat loss, EMCY and a stalled controller"
