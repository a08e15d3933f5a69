#!/usr/bin/env bash
# The soak over CAN, inside User-Mode Linux (--links 5; docs/can.md "Soak"): the rig of the
# story (can_bench.sh: the virtual robot with the ODE HRP-2, the controller walking on the
# flashed model table and a freshly trained, flashed primitive table), then goal after goal for MINUTES:
# each goal 2.3-2.8 m ahead (object 0.12-0.27 m deep, seeded), sent with cansend while the
# robot stands; every third goal is followed two steps into its walk by a re-plan to a
# drawer 0.15 m further. Each waits for walking, reaching, returning and standing again.
# The soak ends early when the controller stops (a fault: fault 8 fell) or a state does
# not come. can_check_soak.py judges and reports from the virtual robot's record of each
# placement and the controller's summary: the whole time run without a fall or stop, goals
# reached, hand errors, odometry drift against the true pelvis, missed deadlines and late
# ticks, heap allocations, frames lost, bus load.
#   can_soak.sh CONTROLLER SIM CLI URDF MINUTES [CONTROLLER EMULATOR ARGS...]
set -u
ctrl=$1 sim=$2 cli=$3 urdf=$4 minutes=$5
shift 5
emu=("$@")
here=$(cd "$(dirname "$0")" && pwd)
name=can_soak keep=${WALKREACH_SOAK_DIR:-}
. "$here/can_bench.sh"
make_tables
start_rig --truth-log "$work/truth.csv"  # the true pelvis, hands, grasps and drawer per period: the record of a stop
flash_tables
bench_rt

le16() { local v=$(( ($1 + 65536) % 65536 )); printf "%02X%02X" $((v & 255)) $((v >> 8)); }
goal_frame() { echo "210#$(le16 $1)$(le16 0)$(le16 $2)$(le16 $3)"; }  # distance mm, depth mm, sequence
RANDOM=14  # seeded: the same goals every run
seq=0 goals=0 replans=0
: > "$work/goals.csv"; echo "sequence,distance_m,depth_m,replan_of" >> "$work/goals.csv"
end=$((SECONDS + 60 * minutes))
while [ $SECONDS -lt $end ]; do
  seq=$((seq + 1)) goals=$((goals + 1))
  d=$((2300 + RANDOM % 501)) p=$((120 + RANDOM % 151))
  echo "== goal $seq: $d mm, object $p mm deep ($((end - SECONDS)) s left)"
  echo "$seq,$d,$p," >> "$work/goals.csv"
  rt cansend vcan4 "$(goal_frame $d $p $seq)"
  wait_frame " 190#04" 30 || fail "goal $seq: the robot did not start walking"
  if [ $((goals % 3)) -eq 0 ]; then
    wait_frame " 190#04[0-9A-F]{4}(0[2-9A-F]|[1-9A-F][0-9A-F])" 60 || fail "goal $seq: the robot did not walk two steps"
    first=$seq seq=$((seq + 1)) replans=$((replans + 1))
    # the drawer 0.15 m further than goal $first's, from where the pelvis is now: the bench
    # does not know that, so it sends the distance from the pelvis at goal $first less 2 steps
    # of 0.24 m; what counts is that the controller re-plans and the world agrees (the
    # virtual robot places the cabinet from the true pelvis when it sees the frame)
    d2=$((d + 150 - 480))
    echo "$seq,$d2,$p,$first" >> "$work/goals.csv"
    rt cansend vcan4 "$(goal_frame $d2 $p $seq)"
  fi
  # each state in turn, or a stop (STATUS state 3: a fault, for example fault 8 fell)
  for want in 05 07 01; do
    wait_frame " 190#($want|03)" 120 || { outcome="goal $seq: no STATUS state $want within 120 s"; break 2; }
    [[ $BASH_REMATCH == " 190#03" ]] && { outcome="goal $seq: the controller stopped (STATUS state 3)"; break 2; }
  done
  pause 1
done
outcome=${outcome:-completed}
echo "== $goals goals, $replans re-plans in $((SECONDS / 60)) of $minutes min: $outcome"
echo "$outcome" > "$work/outcome.out"
finish
cat "$work/ctrl.out"
tail -n 3 "$work/sim.out"
echo "network backlog drops during the soak: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_soak.py" "$work" "$minutes" "$outcome" "$SECONDS" || fail "checks"
if [ -n "$keep" ]; then cp "$work/goals.csv" "$work/soak.json" "$keep"/; fi
echo "PASS: the soak over CAN"
