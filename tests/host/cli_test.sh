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
refused "walk without tables" "walkreach sim" "requires --model" sim --distance 2 --out "$dir/out"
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

echo "$checks checks, $fails failures"
[ $fails -eq 0 ]
