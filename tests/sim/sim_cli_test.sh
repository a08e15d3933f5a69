#!/bin/bash
# `walkreach sim` on bad input: a one-line error, a non-zero exit, never a crash (exit >= 128).
# usage: sim_cli_test.sh WALKREACH_BINARY TMPDIR
set -u
bin=$1
tmp=$2
mkdir -p "$tmp"
fail=0
expect_error() {  # expect_error DESCRIPTION ARGS...
  local what=$1
  shift
  "$bin" sim "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 0 ] || [ $rc -ge 128 ]; then
    echo "FAIL: $what: exit $rc"; fail=1; return
  fi
  if [ "$(grep -c . "$tmp/err")" -lt 1 ] || ! head -1 "$tmp/err" | grep -q "walkreach sim"; then
    echo "FAIL: $what: no error line"; cat "$tmp/err"; fail=1; return
  fi
  echo "ok: $what -> exit $rc: $(head -1 "$tmp/err")"
}
expect_error "unknown posture" --posture lotus --duration 1
expect_error "missing URDF" --urdf /nonexistent/hrp2.urdf --duration 1
expect_error "zero duration" --duration 0
expect_error "negative duration" --duration -3
expect_error "non-numeric duration" --duration ten
expect_error "unknown option" --colour blue
expect_error "unknown motion" --motion moonwalk --duration 1
expect_error "unknown stepper" --stepper euler --duration 1
expect_error "missing value" --duration
expect_error "unwritable output" --duration 0.05 --out /proc/walkreach_sim_out --no-plots
exit $fail
