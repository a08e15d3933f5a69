#!/usr/bin/env bash
# The walkreach command line (host/cli, CLI11; docs/host.md "Command line"): every command
# has a generated --help; an unknown command or option, a missing required option, a
# non-finite number, and an option that does not apply are refused with exit 2 and a first
# stderr line "walkreach COMMAND: ..." that names the option; nothing runs.
set -u
walkreach=${1:?walkreach binary}
dir=${2:?work dir}
mkdir -p "$dir"
fails=0
checks=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# refused NAME PREFIX PATTERN ARGS...: exit 2, first stderr line starts with PREFIX and
# matches PATTERN, nothing on stdout, no file written into $dir/out.
refused() {
  local name=$1 prefix=$2 pattern=$3
  shift 3
  checks=$((checks + 1))
  rm -rf "$dir/out"
  "$walkreach" "$@" >"$dir/stdout" 2>"$dir/stderr"
  local rc=$?
  local first
  first=$(head -1 "$dir/stderr")
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($first)"
  case "$first" in "$prefix:"*) ;; *) fail "$name: first stderr line '$first' does not start with '$prefix:'" ;; esac
  echo "$first" | grep -q -- "$pattern" || fail "$name: '$first' lacks '$pattern'"
  [ ! -s "$dir/stdout" ] || fail "$name: wrote to stdout: $(head -2 "$dir/stdout")"
  [ ! -e "$dir/out" ] || fail "$name: created $dir/out"
  echo "ok: $name -> $first"
}

# --help of the top level and of every command: exit 0, a usage line, each option listed.
commands=("sim" "wpg" "wpg table" "wpg gains" "train" "plan" "goal" "flash" "keygen" "monitor" "model build"
          "table check" "demos generate" "can test-table")
"$walkreach" --help >"$dir/help" 2>&1 || fail "walkreach --help exits non-zero"
for c in "${commands[@]}"; do
  checks=$((checks + 1))
  # shellcheck disable=SC2086
  "$walkreach" $c --help >"$dir/help" 2>&1 || { fail "walkreach $c --help exits non-zero"; continue; }
  grep -q "^Usage: walkreach $c" "$dir/help" || fail "walkreach $c --help has no usage line: $(head -2 "$dir/help")"
  grep -q -- "-h,--help" "$dir/help" || fail "walkreach $c --help lists no options"
  word=${c%% *}
  "$walkreach" --help | grep -q "^  $word " ||
    fail "walkreach --help does not list $word"
done
"$walkreach" sim --help >"$dir/help" 2>&1
for o in --distance --depth --lateral --jump-at --jump-to --filter --hands --model --table --out --physics-dt; do
  grep -q -- "$o" "$dir/help" || fail "walkreach sim --help does not list $o"
done

refused "unknown command" "walkreach" "unknown command 'dance'" dance
refused "unknown sub-command" "walkreach model" "unknown command 'shrink'" model shrink
refused "group without sub-command" "walkreach model" "subcommand is required" model
refused "unknown option (sim)" "walkreach sim" "colour" sim --colour blue --out "$dir/out"
refused "unknown option (goal)" "walkreach goal" "speed" goal --bus vcan0 --distance 1 --depth 0.2 --speed 3
refused "missing required (goal)" "walkreach goal" "--depth is required" goal --bus vcan0 --distance 1
refused "NaN number (goal)" "walkreach goal" "not a finite number: 'nan'" goal --bus vcan0 --distance nan --depth 0.2
refused "infinite number (sim)" "walkreach sim" "not a finite number: 'inf'" sim --duration inf --out "$dir/out"
refused "NaN number (plan)" "walkreach plan" "not a finite number" plan --table x --distance 1 --depth NaN --out "$dir/out"
refused "out of range (sim)" "walkreach sim" "physics-dt" sim --physics-dt 0.01 --out "$dir/out"
refused "not a choice (sim)" "walkreach sim" "filter" sim --distance 2 --model m --table t --filter lots --out "$dir/out"
refused "walk option without the walk" "walkreach sim" "--depth requires --distance" sim --depth 0.2 --out "$dir/out"
refused "scene option without the scene" "walkreach sim" "--object-depth requires --drawer-distance" \
  sim --object-depth 0.2 --out "$dir/out"
refused "push time without a push" "walkreach sim" "--push-at requires --push" sim --push-at 1 --out "$dir/out"
refused "walk and a motion" "walkreach sim" "excludes" \
  sim --distance 2 --model m --table t --motion squat --out "$dir/out"
refused "walk without tables" "walkreach sim" "needs --model and --table, or --training" sim --distance 2 --out "$dir/out"
refused "jump without its target" "walkreach sim" "--jump-at requires --jump-to" \
  sim --distance 2 --model m --table t --jump-at 3 --out "$dir/out"
refused "limits from a URDF and a model" "walkreach train" "excludes" \
  train --demos d --out "$dir/out" --model m --urdf u
refused "malformed model hash" "walkreach can test-table" "not a 64-bit hexadecimal number: 'xyz'" \
  can test-table --model-hash xyz --out "$dir/out"
refused "negative model hash" "walkreach wpg table" "not a 64-bit hexadecimal number: '-1'" \
  wpg table --model-hash -1 --out "$dir/out"
refused "stop steps without a stop" "walkreach wpg" "--stop-steps requires --stop-at" wpg --stop-steps 2 --out "$dir/out"
refused "goal sequence out of range" "walkreach goal" "sequence" \
  goal --bus vcan0 --distance 1 --depth 0.2 --sequence 70000
refused "flash fault injection negative" "walkreach flash" "cut-after" \
  flash --bus vcan0 --key k --cut-after -3 "$dir/out"
refused "extra argument" "walkreach table check" "not expected" table check a b

# monitor --replay: a candump -L log decoded with the project's DBC files. The expected
# values are worked out by hand from the byte layouts of docs/can.md, not by the codecs.
cat > "$dir/replay.log" <<'LOG'
(1797600000.000000) vcan4 210#C409000096000200
(1797600000.005000) vcan4 190#0400000502000305
(1797600000.010000) vcan0 1A8#0F00ECFF70173200
(1797600000.015000) vcan4 390#0080008088130000
(1797600000.020000) vcan0 190#3712FC510D00E7FF
(1797600000.025000) vcan4 210#C4090000
LOG
checks=$((checks + 1))
"$walkreach" monitor --replay "$dir/replay.log" > "$dir/replay.out" 2> "$dir/replay.err"
rc=$?
[ $rc -eq 0 ] || fail "replay: exit $rc ($(head -1 "$dir/replay.err"))"
expect() {
  grep -qF -- "$1" "$dir/replay.out" || fail "replay: no '$1' in: $(cat "$dir/replay.out")"
}
expect "0.000000 vcan4  0x210 GOAL distance=2.5 m lateral=0 m depth=0.15 m sequence=2"
expect "0x190 STATUS state=walking fault=none fault_node=0 step_index=5 goal_sequence=2 has_goal=1 table_active=1"
expect "0x1A8 TPDO1_RIGHT_FOOT_FT ft_force_x_right=1.5 N ft_force_y_right=-2 N ft_force_z_right=600 N ft_torque_x_right=0.5 N.m"
expect "0x390 TELEMETRY zmp_x=not_available zmp_y=not_available tick_period=5000 us late_ticks=0"
# the same id on a drive bus is another message: node 16's TPDO1 (0x190 = 0x180 + 16)
expect "vcan0  0x190 TPDO1_HEAD_JOINT1 statusword_16=4663 position_actual_16=0.872956 rad torque_actual_16=-25"
expect "0x210 GOAL: dlc 4, expected 8"
expect "6 frames, 0 unreadable lines"
# --plots: every decoded signal in replay.csv (the same hand-worked values), and the plot
checks=$((checks + 1))
"$walkreach" monitor --replay "$dir/replay.log" --plots "$dir/replay_plots" > "$dir/replay.out" 2> "$dir/replay.err"
rc=$?
[ $rc -eq 0 ] || fail "replay --plots: exit $rc ($(head -3 "$dir/replay.err"))"
row() {
  grep -qxF -- "$1" "$dir/replay_plots/replay.csv" || fail "replay.csv: no row '$1' in: $(cat "$dir/replay_plots/replay.csv")"
}
row "0,vcan4,528,GOAL,distance,2.5,"
row "0.0050000000000000001,vcan4,400,STATUS,state,4,walking"
row "0.0050000000000000001,vcan4,400,STATUS,step_index,5,"
row "0.014999999999999999,vcan4,912,TELEMETRY,zmp_x,-3.2768000000000002,not_available"
grep -q "^0.02,vcan0,400,TPDO1_HEAD_JOINT1,position_actual_16,0.87295" "$dir/replay_plots/replay.csv" ||
  fail "replay.csv: the drive bus's 0x190 as node 16's TPDO1"
# 4 GOAL + 12 STATUS + 4 F/T + 4 TELEMETRY + 3 TPDO1 signals; the short GOAL frame has none
rows=$(grep -vc "^#" "$dir/replay_plots/replay.csv")
[ "$rows" -eq $((1 + 4 + 12 + 4 + 4 + 3)) ] || fail "replay.csv: $rows lines, expected the header and 27 signals"
[ -s "$dir/replay_plots/replay.png" ] || fail "replay --plots: no replay.png ($(cat "$dir/replay.out" | tail -1))"
refused "plots without a replay" "walkreach monitor" "requires --replay" monitor --bus vcan0 --plots "$dir/p"
echo "(1797600000.0) vcan4 not-a-frame" >> "$dir/replay.log"
checks=$((checks + 1))
"$walkreach" monitor --replay "$dir/replay.log" > "$dir/replay.out" 2>&1
[ $? -eq 1 ] || fail "replay: an unreadable line did not give exit 1"
grep -q "line 7: not a candump -L frame" "$dir/replay.out" || fail "replay: the unreadable line was not named"
refused "replay and a live bus" "walkreach monitor" "excludes" monitor --bus vcan0 --replay "$dir/replay.log"
refused "neither a bus nor a replay" "walkreach monitor" "give --bus" monitor

echo "$checks checks, $fails failures"
[ $fails -eq 0 ]
