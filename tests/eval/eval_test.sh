#!/usr/bin/env bash
# The paper's evaluation end to end (docs/eval.md): the training loop, `walkreach eval
# --quick`, the same evaluation as two shards run by GNU parallel and merged (the merged
# results.json must equal the unsharded one), a resume that re-runs only a deleted run,
# bad input refused with a message; then eval_check.py recomputes the report's figures
# from the runs' own files (metrics.json, log.csv) and the training loop's choice of runs.
set -u
walkreach=$1 urdf=$2 dir=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$walkreach" model build --urdf "$urdf" --out "$dir/hrp2.model" >/dev/null || { echo "FAIL: model build"; exit 1; }
"$walkreach" demos generate --out "$dir/demos" >/dev/null 2>&1 || { echo "FAIL: demos"; exit 1; }
"$walkreach" train-loop --demos "$dir/demos" --model "$dir/hrp2.model" --out "$dir/training" --jobs 2 \
  > "$dir/train_loop.out" 2>&1 || { cat "$dir/train_loop.out"; echo "FAIL: train-loop"; exit 1; }
grep -v "runs \[" "$dir/train_loop.out"
# a second call is the cache
"$walkreach" train-loop --demos "$dir/demos" --model "$dir/hrp2.model" --out "$dir/training" > "$dir/cached.out" 2>&1 \
  && grep -q "training loop: cached" "$dir/cached.out" || fail "the second train-loop did not use its cache"

"$walkreach" eval --quick --training "$dir/training" --out "$dir/full" --jobs 2 > "$dir/full.out" 2>&1 \
  || { cat "$dir/full.out"; echo "FAIL: eval"; exit 1; }
grep -v "evaluation \[" "$dir/full.out"
# two shards, run by GNU parallel, then merged
parallel -j 2 "$walkreach" eval --quick --training "$dir/training" --out "$dir/shard{}" --shard {}/2 --jobs 1 \
  ">" "$dir/shard{}.out" "2>&1" ::: 1 2 || fail "a shard failed"
"$walkreach" eval --merge "$dir/shard1" "$dir/shard2" --out "$dir/merged" > "$dir/merged.out" 2>&1 \
  || { cat "$dir/merged.out"; fail "merge"; }
# resume: a run whose exit record is gone is run again, and only that one
rm "$dir/full/runs/g03_naive_4+3/exit.json"
cp "$dir/full/results.json" "$dir/results_before_resume.json"
"$walkreach" eval --quick --training "$dir/training" --out "$dir/full" --jobs 2 > "$dir/resume.out" 2>&1 \
  || { cat "$dir/resume.out"; fail "resume"; }
grep -q " 1 to do$" "$dir/resume.out" || { cat "$dir/resume.out"; fail "the resume did not run exactly the one missing run"; }
cmp -s "$dir/full/results.json" "$dir/results_before_resume.json" || fail "the resumed results differ"

# bad input: a clear message and a non-zero exit, nothing crashed
expect_refusal() {  # code pattern command...
  local code=$1 pattern=$2
  shift 2
  out=$("$@" 2>&1)
  rc=$?
  [ "$rc" -eq "$code" ] || fail "exit $rc (expected $code): $*"
  echo "$out" | grep -q -- "$pattern" || fail "no '$pattern' in: $out"
}
expect_refusal 2 "shard" "$walkreach" eval --quick --training "$dir/training" --out "$dir/bad" --shard 3/2
expect_refusal 2 "shard" "$walkreach" eval --quick --training "$dir/training" --out "$dir/bad" --shard two
expect_refusal 1 "no training_loop.json" "$walkreach" eval --quick --training "$dir/nowhere" --out "$dir/bad"
"$walkreach" eval --quick --seed 7 --training "$dir/training" --out "$dir/other_seed" --shard 1/2 >/dev/null 2>&1 \
  || fail "a shard of another seed"
expect_refusal 1 "another evaluation" "$walkreach" eval --merge "$dir/shard1" "$dir/other_seed" --out "$dir/bad_merge"
expect_refusal 1 "other goals" "$walkreach" eval --quick --seed 7 --training "$dir/training" --out "$dir/full"
mkdir -p "$dir/empty_demos"
expect_refusal 1 "found 0 trial\*.csv files, need at least 3" "$walkreach" train-loop --demos "$dir/empty_demos" --model "$dir/hrp2.model" \
  --out "$dir/bad_training"

# walkreach sim on a training directory: the table it names, the model it trained on
"$walkreach" sim --mode naive --sources 5+4 --distance 1.9 --depth 0.2 --training "$dir/training" --no-logs \
  --out "$dir/naive_cli" > /dev/null 2>&1 || fail "sim --mode naive --training"
python3 - "$dir" <<'PY' || fail "sim --training took another table"
import json, os, sys
m = json.load(open(os.path.join(sys.argv[1], "naive_cli", "metrics.json")))
assert m["mode"] == "naive", m["mode"]
assert m["tables"]["primitives"].endswith("/training/naive_5+4.table"), m["tables"]
assert os.path.samefile(m["tables"]["model"], os.path.join(sys.argv[1], "hrp2.model")), m["tables"]
PY
expect_refusal 2 "needs --model and --table" "$walkreach" sim --distance 2.6 --depth 0.2

python3 "$here/eval_check.py" "$dir" || fails=$((fails + 1))
[ "$fails" -eq 0 ] && echo "eval_test: all checks passed" || { echo "eval_test: $fails failures"; exit 1; }
