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
# robot. In UML it shares the one CPU with the FIFO controller and virtual robot; starved
# at normal priority (an emulated controller, or a loaded host), it sent the mid-walk goal
# after the walk had ended. candump and the window from goal 2 to goal 3 run at FIFO 60,
# above them; the rest of the script at normal priority, since its polling at FIFO 60
# stretched the controller's periods.
bench_rt() { chrt -f -p 60 $$ > /dev/null 2>&1 || echo "note: the test bench runs without real-time priority"; }
bench_normal() { chrt -o -p 0 $$ > /dev/null 2>&1 || true; }
ctrl_pid= sim_pid= dump_pid=
finish() {
  if [ -n "$ctrl_pid" ] && kill -TERM "$ctrl_pid" 2>/dev/null; then wait "$ctrl_pid" 2>/dev/null; fi
  if [ -n "$sim_pid" ] && kill -TERM "$sim_pid" 2>/dev/null; then wait "$sim_pid" 2>/dev/null; fi
  if [ -n "$dump_pid" ]; then kill "$dump_pid" 2>/dev/null; wait "$dump_pid" 2>/dev/null; fi
  ctrl_pid= sim_pid= dump_pid=
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp "$work"/*.out "$work"/*.json "$work"/*.log "$work"/*.csv "$keep"/ 2>/dev/null; fi
}
fail() { echo "FAIL: $*"; finish; for f in "$work"/*.out; do echo "--- $f"; cat "$f"; done; exit 1; }
wait_state() {  # state (hex byte) seconds: wait until a STATUS frame has shown it
  for _ in $(seq 1 $((5 * $2))); do grep -q " 190#$1" "$work/node.log" && return 0; sleep 0.2; done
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
chrt -f 60 stdbuf -oL candump -L vcan4,190:7FF,290:7FF,390:7FF,210:7FF > "$work/node.log" &
dump_pid=$!
"$sim" --robot ode --scene-from-goals --node-bus vcan4 --rt-priority 40 --report "$work/sim.json" \
  --truth-log "$work/truth.csv" > "$work/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 1 100); do grep -q "virtual CiA 402 drives" "$work/sim.out" && break; sleep 0.1; done
grep -q "ODE robot" "$work/sim.out" || fail "walkreach-virtual-robot did not start with the ODE robot"
# --heartbeat-timeout-ms 5000: the bench's exec of a tool from hostfs (walkreach goal, at
# FIFO 60 above) can hold UML's CPU from the drives for more than a second.
"${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 5000 --sdo-timeout-ms 5000 \
  --state-dir "$state" --public-key "$work/test.pub" --model-table "$work/hrp2.model" \
  > "$work/ctrl.out" 2>&1 &
ctrl_pid=$!
for _ in $(seq 1 150); do grep -q "backend socketcan" "$work/ctrl.out" && break; sleep 0.1; done
grep -q "backend socketcan" "$work/ctrl.out" || fail "controller did not start"
sleep 1

echo "== a goal before any table: refused"
cansend vcan4 210#280A0000C8000100   # goal 1: 2.600 m, 0 m, 0.200 m
sleep 0.5
echo "== flash the trained primitive table"
# at normal priority: a download at FIFO 60 held UML's CPU from the controller
"$cli" flash --bus vcan4 --key "$work/test.key" --no-progress --timeout 10 "$work/prim.table" > "$work/flash.out" 2>&1 \
  || fail "flash: $(cat "$work/flash.out")"
cat "$work/flash.out"
sleep 0.5
bench_rt
echo "== goal 2 with cansend: 2.5 m, object 0.15 m deep"
cansend vcan4 210#C409000096000200   # goal 2: 2.500 m (0x09C4), 0 m, 0.150 m (0x0096)
wait_state 04 10 || fail "the robot did not start walking"
# two steps into the walk (STATUS byte 3): the re-plan then has steps left to change, at any
# speed of the emulation
for _ in $(seq 1 300); do grep -qE " 190#04[0-9A-F]{4}(0[2-9A-F]|[1-9A-F][0-9A-F])" "$work/node.log" && break; sleep 0.2; done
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
bench_normal
cat "$work/goal.out"
echo "== waiting for the reach and the return"
wait_state 05 60 || fail "the robot did not reach"
wait_state 07 60 || fail "the robot did not return"
for _ in $(seq 1 300); do grep " 190#" "$work/node.log" | tail -n 1 | grep -q " 190#01" && break; sleep 0.2; done
sleep 2
echo "== a bad goal (distance not a number): refused, the robot keeps standing"
cansend vcan4 210#0080000000000400
sleep 2
finish
cat "$work/ctrl.out" "$work/sim.out"
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_story.py" "$work" || fail "checks"
# the recorded demo: the node bus log decoded with the project's DBC files
"$cli" monitor --replay "$work/node.log" > "$work/replay.out" || fail "monitor --replay: $(tail -n 3 "$work/replay.out")"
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
