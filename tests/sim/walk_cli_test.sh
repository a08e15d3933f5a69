#!/usr/bin/env bash
# `walkreach sim` with goals (docs/control.md, docs/sim.md "Walking to the drawer"):
#   - the tables are built the way a user builds them (model build, demos, train);
#   - every bad goal is refused with its reason, exit 1, and the robot keeps standing
#     (the metrics of the run say so: one state, no fall, joints at half-sitting);
#   - a walk is deterministic: two identical runs write identical logs;
#   - the closed-loop tick allocates nothing (heap_allocations 0, firmware counted).
set -u
walkreach=$1 urdf=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
key() { python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(json.dumps(eval('m'+sys.argv[2])))" "$1" "$2"; }

"$walkreach" model build --urdf "$urdf" --out "$dir/hrp2.model" >/dev/null || { echo "FAIL: model build"; exit 1; }
"$walkreach" demos generate --out "$dir/demos" >/dev/null || { echo "FAIL: demos"; exit 1; }
"$walkreach" train --demos "$dir/demos" --sources 4+3 --model "$dir/hrp2.model" --out "$dir/prim.table" >/dev/null \
  || { echo "FAIL: train"; exit 1; }
tables=(--model "$dir/hrp2.model" --table "$dir/prim.table")

# bad goals: refused by the controller (reason in goal_verdict), the robot stands 2 s
bad_goal() {  # name, expected verdict, goal options...
  local name=$1 verdict=$2; shift 2
  "$walkreach" sim "$@" "${tables[@]}" --out "$dir/$name" --no-plots >"$dir/$name.out" 2>"$dir/$name.err"
  local rc=$?
  [ $rc -eq 1 ] || fail "$name: exit $rc, expected 1"
  grep -q "goal refused: $verdict" "$dir/$name.err" || fail "$name: stderr lacks 'goal refused: $verdict': $(cat "$dir/$name.err")"
  [ "$(key "$dir/$name/metrics.json" "['goal_verdict']")" = "\"$verdict\"" ] || fail "$name: goal_verdict"
  [ "$(key "$dir/$name/metrics.json" "['state_sequence']")" = '["standing"]' ] || fail "$name: left standing"
  [ "$(key "$dir/$name/metrics.json" "['fell']")" = "false" ] || fail "$name: fell"
  [ "$(key "$dir/$name/metrics.json" "['back_in_half_sitting']")" = "true" ] || fail "$name: not in half-sitting"
}
bad_goal behind behind --distance -0.5 --depth 0.2
bad_goal far "invalid: distance_out_of_range" --distance 9.5 --depth 0.2
bad_goal lateral "invalid: lateral_out_of_range" --distance 2.6 --depth 0.2 --lateral 1.5
bad_goal depth "invalid: depth_out_of_range" --distance 2.6 --depth 0.9
# not finite: refused by the tool before any simulation
"$walkreach" sim --distance nan --depth 0.2 "${tables[@]}" --out "$dir/nan" >"$dir/nan.out" 2>"$dir/nan.err"
[ $? -eq 2 ] || fail "nan: exit code"
grep -q "finite" "$dir/nan.err" || fail "nan: message: $(cat "$dir/nan.err")"

# determinism and allocations on 4 s of a walk (the first steps)
for run in a b; do
  "$walkreach" sim --distance 2.6 --depth 0.2 "${tables[@]}" --max-duration 4 --out "$dir/walk_$run" --no-plots \
    >"$dir/walk_$run.out" 2>&1 || fail "walk $run: exit $?: $(tail -2 "$dir/walk_$run.out")"
done
cmp -s "$dir/walk_a/log.csv" "$dir/walk_b/log.csv" || fail "two identical walks wrote different logs"
[ "$(key "$dir/walk_a/metrics.json" "['state_sequence']")" = '["standing", "walking"]' ] || fail "walk: states"
[ "$(key "$dir/walk_a/metrics.json" "['heap_allocations']")" = "0" ] || fail "walk: heap allocations in the tick"

[ $fails -eq 0 ] && echo "walk_cli_test: all checks passed"
exit $((fails > 0))
