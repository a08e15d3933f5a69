#!/usr/bin/env bash
# The user's story over CAN, inside User-Mode Linux (--links 5; docs/can.md "The walk over
# CAN"): the virtual robot (walkreach-virtual-robot --robot ode: the ODE HRP-2 behind the 30 CiA 402
# drives and the F/T and IMU sensor nodes, the cabinet placed where each accepted goal says)
# and the controller (--walk: both tables from its A/B slots) start with empty slots; a goal
# before any table is refused (not_ready); the primitive table before its model table is
# refused (model_mismatch); the model table built from the URDF (program 2) and then the
# freshly trained primitive table (program 1) are flashed and activate; a goal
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
here=$(cd "$(dirname "$0")" && pwd)
name=can_story keep=${WALKREACH_STORY_DIR:-}
. "$here/can_bench.sh"
make_tables
start_rig --truth-log "$work/truth.csv"

echo "== a goal before any table: refused"
cansend vcan4 210#280A0000C8000100   # goal 1: 2.600 m, 0 m, 0.200 m
pause 0.5
echo "== the primitive table before its model table: refused (model_mismatch)"
flash "$work/prim.table" > "$work/flash.out" 2>&1
rc=$?
cat "$work/flash.out"
[ $rc -eq 1 ] && grep -q "refused by the controller: model_mismatch" "$work/flash.out" ||
  fail "a primitive table was not refused before its model table (exit $rc)"
pause 0.5
echo "== flash the model table, then the trained primitive table"
flash_tables
bench_rt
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
# the flash verdicts of both programs, as the FLASH frames reported them
grep -m1 "FLASH flash_status=activated .*program=model" "$work/replay.out" || fail "the decoded log has no model table activated"
grep -m1 "FLASH flash_status=activated .*program=primitives" "$work/replay.out" ||
  fail "the decoded log has no primitive table activated"
grep -q "REJECT reason=not_ready .*rejected_sequence=1 " "$work/replay.out" || fail "the decoded log lacks goal 1's not_ready"
grep -q "REJECT reason=non_finite .*rejected_sequence=4 " "$work/replay.out" || fail "the decoded log lacks goal 4's non_finite"
! grep -qE "unknown id|: dlc " "$work/replay.out" || fail "the decoded log has frames the DBC does not describe"
tail -n 1 "$work/replay.out"
echo "PASS: the story over CAN"
