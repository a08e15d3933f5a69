#!/usr/bin/env bash
# The user's story over CAN, inside User-Mode Linux (--links 5; docs/can.md "The walk over
# CAN"): the virtual robot (walkreach-virtual-robot --robot ode: the ODE HRP-2 behind the 30 CiA 402
# drives and the F/T and IMU sensor nodes, the cabinet placed where each accepted goal says)
# and the controller with the model table (--model-table) start; a goal before any table is
# refused (not_ready); a freshly trained primitive table is flashed and activates; a goal
# sent with cansend walks the robot to the drawer; a new goal sent mid-walk with
# `walkreach goal` re-plans; after the reach and the return a bad goal (distance not a
# number) is refused with its reason while the robot keeps standing. The run is judged on
# the simulation's own report (can_check_story.py): no fall, the handle grasped, the drawer
# opened, the object reached; and on the frames: states, steps, ZMP against the simulation's.
#   can_story.sh CONTROLLER SIM CLI URDF [CONTROLLER EMULATOR ARGS...]
set -u
ctrl=$1 sim=$2 cli=$3 urdf=$4
shift 4
emu=("$@")
if [ ${#emu[@]} -gt 0 ]; then export WALKREACH_VCAN_EMULATED=1; fi
here=$(cd "$(dirname "$0")" && pwd)
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/can_story.XXXXXX)
state=$(mktemp -d /tmp/can_story_state.XXXXXX)
keep=${WALKREACH_STORY_DIR:-}
cp "$cli" "$work/walkreach" && cli="$work/walkreach"
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
# The test bench (this script, candump, walkreach goal) is a separate computer on a real
# robot. In UML it shares the one CPU with the FIFO controller and virtual robot. candump
# and the goals' senders run at FIFO 60, above them: starved at normal priority (an
# emulated controller, or a loaded host), the mid-walk goal went out after the walk had
# ended. The script itself stays at normal priority and starts each sender with
# `chrt -f 60`, so that its fork runs at normal priority: a bench at FIFO 60 whose forks and
# execs ran there held the controller for 0.65-0.74 s at each goal (UML's kernel is not
# preemptive).
rt() { chrt -f 60 "$@"; }
ctrl_pid= sim_pid= dump_pid=
finish() {
  if [ -n "$ctrl_pid" ] && kill -TERM "$ctrl_pid" 2>/dev/null; then wait "$ctrl_pid" 2>/dev/null; fi
  if [ -n "$sim_pid" ] && kill -TERM "$sim_pid" 2>/dev/null; then wait "$sim_pid" 2>/dev/null; fi
  if [ -n "$dump_pid" ]; then kill "$dump_pid" 2>/dev/null; wait "$dump_pid" 2>/dev/null; fi
  ctrl_pid= sim_pid= dump_pid=
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp "$work"/*.out "$work"/*.json "$work"/*.log "$work"/*.csv "$keep"/ 2>/dev/null; fi
}
fail() { echo "FAIL: $*"; finish; for f in "$work"/*.out; do echo "--- $f"; cat "$f"; done; exit 1; }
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

# the tables: the model from the URDF, the primitives trained from fresh demonstrations
"$cli" model build --urdf "$urdf" --out "$work/hrp2.model" > /dev/null || fail "model build"
"$cli" demos generate --out "$work/demos" > /dev/null || fail "demos"
"$cli" train --demos "$work/demos" --sources 4+3 --model "$work/hrp2.model" --out "$work/prim.table" > /dev/null \
  || fail "train"
"$cli" keygen --out "$work/test" > /dev/null || fail "keygen"

# STATUS, REJECT, TELEMETRY and GOAL frames, line-buffered (the script reads STATUS from it as
# it runs); the kernel filter keeps the table download's 24,000 SDO frames from waking it
: > "$work/node.log"; : > "$work/sim.out"; : > "$work/ctrl.out"  # there before their readers open them
chrt -f 60 stdbuf -oL candump -L vcan4,190:7FF,290:7FF,390:7FF,210:7FF > "$work/node.log" &
dump_pid=$!
exec {node_log}< "$work/node.log"
wait_frame() { wait_line $node_log "$1" "$2"; }  # wait_frame REGEX SECONDS, on the node bus log
"$sim" --robot ode --scene-from-goals --node-bus vcan4 --rt-priority 40 --report "$work/sim.json" \
  --truth-log "$work/truth.csv" > "$work/sim.out" 2>&1 &
sim_pid=$!
exec {sim_out}< "$work/sim.out"
wait_line $sim_out "virtual CiA 402 drives.*ODE robot" 10 || fail "walkreach-virtual-robot did not start with the ODE robot"
# --heartbeat-timeout-ms 5000: the bench's exec of a tool from hostfs (walkreach goal, at
# FIFO 60 above) can hold UML's CPU from the drives for more than a second.
"${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 5000 --sdo-timeout-ms 5000 \
  --state-dir "$state" --public-key "$work/test.pub" --model-table "$work/hrp2.model" \
  > "$work/ctrl.out" 2>&1 &
ctrl_pid=$!
exec {ctrl_out}< "$work/ctrl.out"
wait_line $ctrl_out "backend socketcan" 15 || fail "controller did not start"
wait_frame " 190#01" 60 || fail "the controller did not report standing"
pause 1

echo "== a goal before any table: refused"
cansend vcan4 210#280A0000C8000100   # goal 1: 2.600 m, 0 m, 0.200 m
pause 0.5
echo "== flash the trained primitive table"
# at normal priority: a download at FIFO 60 held UML's CPU from the controller
"$cli" flash --bus vcan4 --key "$work/test.key" --no-progress --timeout 10 "$work/prim.table" > "$work/flash.out" 2>&1 \
  || fail "flash: $(cat "$work/flash.out")"
cat "$work/flash.out"
pause 0.5
echo "== goal 2 with cansend: 2.5 m, object 0.15 m deep"
rt cansend vcan4 210#C409000096000200   # goal 2: 2.500 m (0x09C4), 0 m, 0.150 m (0x0096)
wait_frame " 190#04" 10 || fail "the robot did not start walking"
# two steps into the walk (STATUS byte 3): the re-plan then has steps left to change, at any
# speed of the emulation
wait_frame " 190#04[0-9A-F]{4}(0[2-9A-F]|[1-9A-F][0-9A-F])" 60 || fail "the robot did not walk two steps"
# The re-plan: the same drawer as the perception sees it now, from the true pelvis (the
# virtual robot's truth log): the cabinet moves by what the pelvis moved between the read
# and the goal's arrival (a few cm), and the plan changes accordingly.
cabinet_x=$(sed -n 's/.*goal 2 placed the cabinet at x \([-0-9.]*\) m, y \([-0-9.]*\) m.*/\1 \2/p' "$work/sim.out")
[ -n "$cabinet_x" ] || fail "the first goal did not place the cabinet"
replan=$(tail -n 1 "$work/truth.csv" | awk -F, -v cx="${cabinet_x% *}" -v cy="${cabinet_x#* }" \
  '{ dx = cx - $6; dy = cy - $7; c = cos($8); s = sin($8); printf "%.3f %.3f", c * dx + s * dy, -s * dx + c * dy }')
read -r d2 y2 <<< "$replan"
echo "== goal 3 mid-walk with walkreach goal: the drawer $d2 m ahead, $y2 m left of the pelvis now"
"$cli" goal --bus vcan4 --distance "$d2" --lateral "$y2" --depth 0.15 --sequence 3 --timeout 5 > "$work/goal.out" 2>&1
cat "$work/goal.out"
echo "== waiting for the reach and the return"
wait_frame " 190#05" 60 || fail "the robot did not reach"
wait_frame " 190#07" 60 || fail "the robot did not return"
wait_frame " 190#01" 60 || fail "the robot did not stand after the return"
pause 2
echo "== a bad goal (distance not a number): refused, the robot keeps standing"
cansend vcan4 210#0080000000000400
pause 2
finish
cat "$work/ctrl.out" "$work/sim.out"
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_story.py" "$work" || fail "checks"
# the recorded demo: the node bus log decoded with the project's DBC files
"$cli" monitor --replay "$work/node.log" --plots "$work/replay" > "$work/replay.out" ||
  fail "monitor --replay: $(tail -n 3 "$work/replay.out")"
[ -s "$work/replay/replay.png" ] || fail "monitor --replay --plots drew no replay.png: $(tail -n 1 "$work/replay.out")"
# every STATUS frame of the log is in the decoded signals, once
status_frames=$(grep -c " 190#" "$work/node.log")
status_rows=$(grep -c ",vcan4,400,STATUS,state," "$work/replay/replay.csv")
[ "$status_frames" -eq "$status_rows" ] || fail "replay.csv has $status_rows STATUS states for $status_frames frames"
if [ -n "$keep" ]; then cp "$work/replay.out" "$work"/replay/* "$keep"/; fi
echo "--- decoded node bus (walkreach monitor --replay), the first frame of each state and the refusals:"
for s in walking reaching holding returning; do
  grep -m1 "STATUS state=$s" "$work/replay.out" || fail "the decoded log has no STATUS state=$s"
done
grep "REJECT" "$work/replay.out" | head -n 2
grep -q "REJECT reason=not_ready .*rejected_sequence=1 " "$work/replay.out" || fail "the decoded log lacks goal 1's not_ready"
grep -q "REJECT reason=non_finite .*rejected_sequence=4 " "$work/replay.out" || fail "the decoded log lacks goal 4's non_finite"
! grep -qE "unknown id|: dlc " "$work/replay.out" || fail "the decoded log has frames the DBC does not describe"
tail -n 1 "$work/replay.out"
echo "PASS: the story over CAN"
