#!/usr/bin/env bash
# The firmware over CAN in closed loop with the ODE-simulated HRP-2, inside User-Mode Linux
# (toolchain/uml-vcan.sh --links 5): walkreach-sim --robot ode backs the 30 CiA 402 drives
# on vcan0..3 with the simulation, stepped in lockstep with the SYNC frames (5 physics steps
# per 5 ms period); the controller (--hal socketcan) is a node on vcan4. The posture change
# to reach_ready (cansend vcan4 310#0101) must be executed by the simulated robot (from
# walkreach-sim's report: simulated joint positions at the reach_ready targets), the robot
# must not fall (waist height), no frame may be lost, and the median period is 5 ms.
#   can_ode_closed_loop.sh CONTROLLER SIM [CONTROLLER EMULATOR ARGS...]
#   (the emulator runs the controller only: SIM and the test tools are host binaries)
set -u
ctrl=$1 sim=$2
shift 2
emu=("$@")
# an emulated controller: its timing is reported, not judged (can_check_*.py)
if [ ${#emu[@]} -gt 0 ]; then export WALKREACH_VCAN_EMULATED=1; fi
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
shm=/dev/shm; [ -w /dev/shm ] || shm=/tmp
work=$(mktemp -d $shm/can_ode_closed_loop.XXXXXX)
. "$here/can_rt_setup.sh"
dropped_before=$(softnet_dropped)
fail() { echo "FAIL: $*"; echo "--- controller"; cat "$work/ctrl.out"; echo "--- sim"; cat "$work/sim.out"; exit 1; }

candump -L vcan4,190:7FF,290:7FF > "$work/node.log" &   # STATUS and REJECT
dump_pid=$!
"$sim" --robot ode --rt-priority 40 --report "$work/sim.json" > "$work/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 1 100); do grep -q "virtual CiA 402 drives" "$work/sim.out" && break; sleep 0.1; done
grep -q "ODE robot" "$work/sim.out" || fail "walkreach-sim did not start with the ODE robot"
sleep 0.3
"${emu[@]}" "$ctrl" --hal socketcan --rt-priority 50 --heartbeat-timeout-ms 1000 > "$work/ctrl.out" 2>&1 &
ctrl_pid=$!
for _ in $(seq 1 150); do grep -q "backend socketcan" "$work/ctrl.out" && break; sleep 0.1; done
grep -q "backend socketcan" "$work/ctrl.out" || fail "controller did not start"
sleep 1.5
# Posture change: reach_ready (2 s ramp in the controller), then standing in it.
cansend vcan4 310#0101
sleep 4
kill -TERM $ctrl_pid
wait $ctrl_pid
ctrl_status=$?
sleep 0.5
kill -TERM $sim_pid; wait $sim_pid
kill $dump_pid 2>/dev/null; wait $dump_pid 2>/dev/null
cat "$work/sim.out" "$work/ctrl.out"
[ $ctrl_status -eq 0 ] || fail "controller exit $ctrl_status"
echo "network backlog drops during the test: $(( $(softnet_dropped) - dropped_before ))"
python3 "$here/can_check_ode_closed_loop.py" "$work" "$root/firmware/app/postures.hpp" \
  "$root/firmware/model/hrp2_robot.hpp" || fail "checks"
echo "PASS: CAN closed loop with the ODE robot"
