#!/usr/bin/env bash
# The virtual robot's command line (walkreach-virtual-robot, hal/linux ArgList): the defaults parse
# (the default bus list reaches the sockets), and an unknown option, a malformed value, a
# value not in its set and an option without the one it needs are refused with exit 2 and
# a line naming the option, before any bus is opened.
set -u
sim=${1:?walkreach-virtual-robot binary}
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
run() { out=$("$sim" "$@" 2>&1); rc=$?; echo "\$ walkreach-virtual-robot $* -> exit $rc: $(echo "$out" | head -1)"; }

# defaults: the buses are vcan0..3; on a host without them the socket refuses, never usage
run --seconds 0.2
[ $rc -ne 2 ] && ! echo "$out" | grep -q "usage:" || fail "defaults refused: $out"
echo "$out" | grep -q "cannot open vcan0" || [ $rc -eq 0 ] || fail "default buses not vcan0..: $out"
run --buses wrnone0,wrnone1 --seconds 0.2
echo "$out" | grep -q "cannot open wrnone0" || fail "--buses not used: $out"

refused() {  # refused PATTERN ARGS...
  local pattern=$1
  shift
  run "$@"
  [ $rc -eq 2 ] || fail "$*: exit $rc, expected 2"
  echo "$out" | head -1 | grep -q -- "$pattern" || fail "$*: first line lacks '$pattern': $out"
}
refused "colour" --colour blue
refused "seconds" --seconds 1x
refused "'lego' is not ode or servo" --robot lego
refused "'sideways' is not half-sitting or zero" --initial sideways
refused "silence-at: needs --silence-node" --silence-at 3
refused "fault-at: needs --fault-node" --fault-at 3
refused "silence-node" --silence-node x13 --silence-at 3
refused "truth-log: needs --robot ode" --robot servo --truth-log /tmp/truth.csv
refused "scene-from-goals: needs --node-bus and --robot ode" --robot servo --scene-from-goals --node-bus vcan4
# the default robot is the ODE HRP-2: its options need no --robot (the run ends at the bus)
run --seconds 0.2 --buses wrnone0 --truth-log /dev/null
echo "$out" | grep -q "cannot open wrnone0" || fail "the default robot is not the ODE robot: $out"
[ $fails -eq 0 ] && echo "PASS: walkreach-virtual-robot options"
exit $((fails > 0))
