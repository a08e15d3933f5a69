#!/usr/bin/env bash
# The include-rules check can fail: on a small tree with three forbidden includes and a
# folder the rules do not know, it exits 1 and names each, and passes the allowed includes.
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=$(python3 "$here/include_rules.py" "$1" "$here/fixture")
rc=$?
echo "$out"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
[ $rc -eq 1 ] || fail "exit $rc, expected 1"
echo "$out" | grep -q '^firmware/wpg/host_include.cpp:3: includes "host/common/json_file.hpp"' || fail "firmware -> host not caught"
echo "$out" | grep -q '^hal/mock/control_include.hpp:3: includes "firmware/control/controller.hpp"' || fail "HAL backend -> control not caught"
echo "$out" | grep -q '^firmware/planner/back_edge.cpp:3: includes "firmware/primitives/primitive_model.hpp"' || fail "planner -> primitives not caught"
echo "$out" | grep -q '^firmware/newstage/stage.cpp: in no folder of the include rules' || fail "unknown folder not caught"
# the allowed includes (one in each fixture file) are checked and not reported
[ "$(echo "$out" | grep -c '^[a-z].*\(: includes \|: in no folder\)')" -eq 4 ] || fail "allowed includes reported as forbidden"
echo "$out" | grep -q "6 includes checked, 4 problems" || fail "counts"
[ $fails -eq 0 ] && echo "PASS: every forbidden include of the fixture caught"
exit $((fails > 0))
