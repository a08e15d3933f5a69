#!/usr/bin/env bash
# walkreach model build / table check end to end: a good URDF builds and checks; bad input
# gets a one-line error and a non-zero exit, never a crash (exit codes >= 128).
set -u
walkreach=${1:?walkreach binary}
urdf=${2:?hrp2.urdf}
dir=${3:?work dir}
mkdir -p "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect_error NAME PATTERN CMD...: exit 1, stderr one line matching PATTERN.
expect_error() {
  local name=$1 pattern=$2
  shift 2
  "$@" >"$dir/out" 2>"$dir/err"
  local rc=$?
  [ $rc -eq 1 ] || fail "$name: exit $rc, expected 1"
  [ "$(wc -l <"$dir/err")" -eq 1 ] || fail "$name: stderr is not one line: $(cat "$dir/err")"
  grep -q -- "$pattern" "$dir/err" || fail "$name: stderr lacks '$pattern': $(cat "$dir/err")"
}

"$walkreach" model build --urdf "$urdf" --out "$dir/hrp2.model" >"$dir/out" 2>"$dir/err" || fail "build: $(cat "$dir/err")"
"$walkreach" table check "$dir/hrp2.model" >"$dir/check" 2>"$dir/err" || fail "check: $(cat "$dir/err")"
grep -q "kind          model" "$dir/check" || fail "check does not print the kind"
grep -q "30 joints, 31 bodies, 38 frames" "$dir/check" || fail "check does not print the model"
grep -q "RLEG_JOINT0" "$dir/check" || fail "check does not list the joints"
grep -q "half-sitting  base" "$dir/check" || fail "check does not print half-sitting"

sed -E 's|<mass value="1.67164[0-9]*"|<mass value="nan"|' "$urdf" >"$dir/nan.urdf"
expect_error nan "link 'RLEG_LINK5'.*not finite" "$walkreach" model build --urdf "$dir/nan.urdf" --out "$dir/x.model"
sed 's|type="revolute">|type="spherical">|' "$urdf" >"$dir/type.urdf"
expect_error type "unknown joint type 'spherical'" "$walkreach" model build --urdf "$dir/type.urdf" --out "$dir/x.model"
expect_error missing "cannot open" "$walkreach" model build --urdf "$dir/none.urdf" --out "$dir/x.model"
[ -e "$dir/x.model" ] && fail "a failed build wrote its output"

head -c 5000 "$dir/hrp2.model" >"$dir/truncated.model"
expect_error truncated "truncated" "$walkreach" table check "$dir/truncated.model"
cp "$dir/hrp2.model" "$dir/corrupt.model"
printf '\x55' | dd of="$dir/corrupt.model" bs=1 seek=7000 conv=notrunc status=none
expect_error corrupted "crc_mismatch" "$walkreach" table check "$dir/corrupt.model"
# A file is one table: 64 zero bytes after the declared end are refused, with their count.
cp "$dir/hrp2.model" "$dir/padded.model"
head -c 64 /dev/zero >>"$dir/padded.model"
expect_error padded "64 bytes follow the table's declared end" "$walkreach" table check "$dir/padded.model"

[ $fails -eq 0 ] && echo "model_cli_test: all checks passed"
exit $((fails > 0))
