# Sourced by the vcan tests that walk the robot over CAN (can_story.sh, can_soak.sh): the
# test bench inside User-Mode Linux. Expects ctrl, sim, cli, urdf, emu (array), here, name
# (the work folder's prefix) and keep (a folder to copy the run's record to, or empty).
# Gives: work, state, the tables (make_tables), the rig (start_rig: candump on the node
# bus, the virtual robot with the scene from the goals, the controller walking on the
# tables of its A/B slots), pause, wait_line, wait_frame, rt, bench_rt, flash (TABLE: its exit code), flash_table (TABLE),
# flash_tables (the model, then the primitives), finish and fail.
if [ ${#emu[@]} -gt 0 ]; then export WALKREACH_VCAN_EMULATED=1; fi
# The table downloads behind an emulator: there the flash tool runs at FIFO 45, between the
# controller (50) and the virtual robot (40), with the controller's SDO timeout at 30 s
# (5 s natively), the tool's at 40 s (10 s) and its wait for the activation's verdict at
# 120 s. Measured 2026-12-25 with a virtual robot that answered each SYNC at once (since
# reverted, docs/can.md "The virtual robot"): the FIFO processes left a normal-priority
# tool no CPU, a download stalled past 30 s, and the verdict came 33 s after the primitive
# table's first SDO frame. Kept as a bench allowance, not the robot's.
sdo_timeout_ms=5000 flash_rt=() flash_args=(--timeout 10)
if [ -n "${WALKREACH_VCAN_EMULATED:-}" ]; then
  sdo_timeout_ms=30000 flash_rt=(chrt -f 45) flash_args=(--timeout 40 --verdict-timeout 120)
fi
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/$name.XXXXXX)
state=$(mktemp -d /tmp/${name}_state.XXXXXX)  # on hostfs: real fsync and rename
cp "$cli" "$work/walkreach" && cli="$work/walkreach"
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
# The test bench (this script, candump, walkreach goal) is a separate computer on a real
# robot. In UML it shares the one CPU with the FIFO controller and virtual robot. candump
# and cansend run at FIFO 60, above them. The script itself stays at normal priority
# natively and starts cansend with `chrt -f 60`, so that its fork runs at normal priority:
# a bench at FIFO 60 whose forks and execs ran there held the controller for 0.65-0.74 s
# at each goal (UML's kernel is not preemptive). Behind an emulator the controller takes
# nearly all of the CPU and a normal-priority bench starves (the flash took 20 s, and the
# wait for the second step outlasted the walk): there the bench runs at FIFO 60 from the
# first walking goal on (bench_rt), paying the forks' stalls, which the lockstep makes
# harmless to the walk.
rt() { chrt -f 60 "$@"; }
bench_rt() {
  [ -n "${WALKREACH_VCAN_EMULATED:-}" ] || return 0
  chrt -f -p 60 $$ > /dev/null 2>&1 || echo "note: the test bench runs without real-time priority"
}
ctrl_pid= sim_pid= dump_pid=
finish() {
  if [ -n "$ctrl_pid" ] && kill -TERM "$ctrl_pid" 2>/dev/null; then wait "$ctrl_pid" 2>/dev/null; fi
  if [ -n "$sim_pid" ] && kill -TERM "$sim_pid" 2>/dev/null; then wait "$sim_pid" 2>/dev/null; fi
  if [ -n "$dump_pid" ]; then kill "$dump_pid" 2>/dev/null; wait "$dump_pid" 2>/dev/null; fi
  ctrl_pid= sim_pid= dump_pid=
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp "$work"/*.out "$work"/*.json "$work"/*.log "$work"/*.csv "$keep"/ 2>/dev/null; fi
}
fail() { echo "FAIL: $*"; finish; for f in "$work"/*.out; do echo "--- $f"; tail -n 200 "$f"; done; exit 1; }
# Once the controller runs, the bench waits and polls with shell builtins only: it reads each
# log on from where it was (an open descriptor) and sleeps in `read -t` on a FIFO nobody
# writes. In UML every fork and exec is kernel work of the one virtual CPU, and UML's kernel
# is not preemptive: a poll loop of grep and sleep (10 execs a second) made late ticks
# steadily, and an exec at FIFO 60 held the controller for up to 0.65 s.
mkfifo "$work/idle" && exec {idle}<> "$work/idle"
pause() { read -t "$1" -u $idle || true; }
wait_line() {  # wait_line FD REGEX SECONDS: until a line read from FD from here on matches
  local line tries=$((20 * $3))
  while [ $tries -gt 0 ]; do
    while IFS= read -r -u "$1" line; do [[ $line =~ $2 ]] && return 0; done
    pause 0.05
    tries=$((tries - 1))
  done
  return 1
}

make_tables() {  # the model from the URDF, the primitives trained from fresh demonstrations
  "$cli" model build --urdf "$urdf" --out "$work/hrp2.model" > /dev/null || fail "model build"
  "$cli" demos generate --out "$work/demos" > /dev/null || fail "demos"
  "$cli" train --demos "$work/demos" --sources 4+3 --model "$work/hrp2.model" --out "$work/prim.table" > /dev/null \
    || fail "train"
  "$cli" keygen --out "$work/test" > /dev/null || fail "keygen"
}

start_rig() {  # start_rig [VIRTUAL ROBOT OPTIONS...]: until the controller reports standing
  # STATUS, REJECT, TELEMETRY, GOAL and FLASH frames, line-buffered (the bench reads STATUS
  # from it as it runs); the kernel filter keeps the table download's SDO frames from waking it
  : > "$work/node.log"; : > "$work/sim.out"; : > "$work/ctrl.out"  # there before their readers open them
  chrt -f 60 stdbuf -oL candump -L vcan4,190:7FF,290:7FF,390:7FF,210:7FF,490:7FF > "$work/node.log" &
  dump_pid=$!
  exec {node_log}< "$work/node.log"
  "$sim" --robot ode --scene-from-goals --node-bus vcan4 --rt-priority 40 --report "$work/sim.json" "$@" \
    > "$work/sim.out" 2>&1 &
  sim_pid=$!
  exec {sim_out}< "$work/sim.out"
  wait_line $sim_out "virtual CiA 402 drives.*ODE robot" 10 || fail "walkreach-virtual-robot did not start with the ODE robot"
  # --heartbeat-timeout-ms 5000: the bench's exec of a tool from hostfs can hold UML's CPU
  # from the drives for more than a second.
  "${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 5000 --sdo-timeout-ms "$sdo_timeout_ms" \
    --state-dir "$state" --public-key "$work/test.pub" --walk \
    > "$work/ctrl.out" 2>&1 &
  ctrl_pid=$!
  exec {ctrl_out}< "$work/ctrl.out"
  wait_line $ctrl_out "backend socketcan" 15 || fail "controller did not start"
  wait_frame " 190#01" 60 || fail "the controller did not report standing"
  pause 1
}
wait_frame() { wait_line $node_log "$1" "$2"; }  # wait_frame REGEX SECONDS, on the node bus log

flash() {  # flash FILE: walkreach flash on the node bus, natively at normal priority (a download at FIFO 60 held UML's CPU)
  "${flash_rt[@]}" "$cli" flash --bus vcan4 --key "$work/test.key" --no-progress "${flash_args[@]}" "$1"
}
flash_table() {  # flash_table FILE: flashed and activated, or the test fails
  flash "$1" > "$work/flash.out" 2>&1 || fail "flash $1: $(cat "$work/flash.out")"
  cat "$work/flash.out"
  pause 0.5
}
flash_tables() {  # the model table (program 2), then the primitive table trained for it (program 1)
  flash_table "$work/hrp2.model"
  flash_table "$work/prim.table"
}
