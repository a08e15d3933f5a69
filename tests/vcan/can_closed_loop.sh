#!/usr/bin/env bash
# Closed loop over vcan, inside User-Mode Linux (toolchain/uml-vcan.sh --links 5): the
# controller (--hal socketcan) drives the 30 virtual CiA 402 drives of walkreach-virtual-robot
# (the ODE HRP-2) on vcan0..3 and is a node on vcan4. Checks: goals by cansend (and by
# `walkreach goal` when the host CLI is given) accepted and reported in STATUS; the posture
# change executed by the simulated robot, which stands throughout in lockstep with SYNC; bad input (wrong DLC, unknown id, NaN, out-of-range, a 10,000
# frames/s flood on the goal id, random frames) rejected with REJECT frames, each tied to
# the frame that caused it by the echoed id, DLC and sequence, while the 5 ms period is
# kept; no frame lost; bus load per bus measured under 60 %.
#   can_closed_loop.sh CONTROLLER SIM FLOOD CLI|- [CONTROLLER EMULATOR ARGS...]
#   (the emulator runs the controller only: SIM and the test tools are host binaries)
set -u
ctrl=$1 sim=$2 flood=$3 cli=$4
shift 4
emu=("$@")
# an emulated controller: its timing is reported, not judged (can_check_*.py)
if [ ${#emu[@]} -gt 0 ]; then export WALKREACH_VCAN_EMULATED=1; fi
here=$(cd "$(dirname "$0")" && pwd)
# Work files and the host CLI in the guest's tmpfs: UML's kernel is not preemptive, and
# every hostfs access (a log line, an exec) holds the one virtual CPU from the RT tasks.
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/can_closed_loop.XXXXXX)
if [ "$cli" != "-" ]; then cp "$cli" "$work/walkreach" && cli="$work/walkreach"; fi
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
fail() { echo "FAIL: $*"; echo "--- controller"; cat "$work/ctrl.out"; echo "--- sim"; cat "$work/sim.out"; exit 1; }

candump -L vcan4,190:7FF,290:7FF > "$work/node.log" &   # STATUS and REJECT only: not the flood itself
dump_pid=$!
"$sim" --rt-priority 40 --report "$work/sim.json" > "$work/sim.out" 2>&1 &
sim_pid=$!
sleep 0.5
"${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 1000 > "$work/ctrl.out" 2>&1 &
ctrl_pid=$!
for _ in $(seq 1 150); do grep -q "backend socketcan" "$work/ctrl.out" && break; sleep 0.1; done
grep -q "backend socketcan" "$work/ctrl.out" || fail "controller did not start"
sleep 1

# Goal 7 by cansend: distance 2.5 m, lateral -0.1 m, depth 0.2 m.
cansend vcan4 210#C4099CFFC8000700
sleep 0.3
if [ "$cli" != "-" ]; then
  "$cli" goal --bus vcan4 --distance 3.0 --depth 0.25 --lateral 0.05 > "$work/cli_goal.out" 2>&1 || fail "walkreach goal: $(cat "$work/cli_goal.out")"
  cat "$work/cli_goal.out"
fi
# Posture change: reach_ready.
cansend vcan4 310#0101
sleep 3
# Bad input, one frame at a time, each sent once the REJECT for the one before has come:
# the controller sends at most one REJECT per tick, for the tick's last reject, so two
# frames handled in one slow tick would leave one REJECT for both. inject.log has the
# frames and the REJECTs in bus order; can_check_closed_loop.py ties each frame to the
# REJECT after it by the echoed id, DLC and goal sequence.
#   wrong DLC; unknown id; goal 501 distance = not a number; goal 502 distance 20 m;
#   goal 503 depth 1.0 m; posture 9 does not exist
# Polled with shell builtins on a small log: under UML, with the controller and the drives
# at real-time priority, every exec and system call of this script waits its turn.
# candump is ready once it logs a probe frame (unknown id 0x7FF: its REJECT comes first).
mkfifo "$work/idle" && exec {idle}<> "$work/idle"     # nobody writes: read -t on it is a builtin sleep
count() { local line; counted=0; while IFS= read -r line; do [[ $line == *" $1#"* ]] && counted=$((counted + 1)); done < "$work/inject.log"; }
candump -L vcan4,210:7FF,123:7FF,310:7FF,290:7FF,7FF:7FF > "$work/inject.log" &
inject_pid=$!
for _ in $(seq 1 60); do cansend vcan4 7FF#; read -t 0.5 -u $idle; count 7FF; [ $counted -gt 0 ] && break; done
# then wait for a REJECT after the last probe logged: every probe (logged or not) answered
answered() { local line i=0; last_probe=-1 last_reject=-1
  while IFS= read -r line; do
    [[ $line == *" 7FF#"* ]] && last_probe=$i; [[ $line == *" 290#"* ]] && last_reject=$i; i=$((i + 1))
  done < "$work/inject.log"; }
for _ in $(seq 1 300); do answered; [ $last_reject -gt $last_probe ] && break; read -t 0.1 -u $idle; done
for frame in 210#C409 123#11 210#008000000000F501 210#204E00000000F601 210#C4090000E803F701 310#0109; do
  count 290; before=$counted
  cansend vcan4 "$frame"
  for _ in $(seq 1 300); do count 290; [ $counted -gt $before ] && break; read -t 0.1 -u $idle; done
done
kill $inject_pid; wait $inject_pid 2>/dev/null
count 290; echo "$counted REJECT frames for 6 bad frames"
# 10,000 frames/s of goals for 3 s, then random frames at 2,000 frames/s for 2 s.
"$flood" vcan4 210 10000 3 goal > "$work/flood.out"
"$flood" vcan4 0 2000 2 random > "$work/random.out"
cat "$work/flood.out" "$work/random.out"
# The node bus queue is small (256 KiB): what the controller could not take was dropped by
# the kernel, so a goal right after the flood is not queued behind it.
sleep 1
cansend vcan4 210#D0070000C8005000     # goal 80: 2.0 m
sleep 0.5
sleep 1
kill -TERM $ctrl_pid   # the controller runs until told to stop: the test's pace is UML's
wait $ctrl_pid
ctrl_status=$?
sleep 0.5
kill -TERM $sim_pid; wait $sim_pid
kill $dump_pid 2>/dev/null; wait $dump_pid 2>/dev/null
cat "$work/ctrl.out"
[ $ctrl_status -eq 0 ] || fail "controller exit $ctrl_status"

echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_closed_loop.py" "$work" "$cli" "$(cd "$here/../.." && pwd)" || fail "checks"
echo "PASS: CAN closed loop"
