#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: installs the dependencies, builds
# everything (host preset), then runs the pipeline as far as it exists today, writing into
# out/:
#   1. model table from the HRP-2 URDF, validated           (walkreach model build / table check)
#   2. demonstrations -> learned primitive table (4+3)      (walkreach demos generate / train)
#   3. a planned drawer approach with a goal jump           (walkreach plan)
#   4. the walking pattern generator walking at 0.3 m/s     (walkreach wpg)
#   5. the ODE HRP-2 standing in half-sitting, 10 s          (walkreach sim)
#   6. the firmware's 5 ms control loop against the mock HAL for 3 s of real time, printing
#      tick timing                                          (walkreach-controller)
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh
cmake --preset host > /dev/null
cmake --build --preset host -j "$(nproc)"

W=build/host/host/walkreach
out=out
mkdir -p "$out"
echo "==== 1. model table"
$W model build --urdf sim/robot/hrp2.urdf --out "$out/hrp2.model"
$W table check "$out/hrp2.model"
echo "==== 2. demonstrations and training (4+3 sources)"
$W demos generate --out "$out/demos"
$W train --demos "$out/demos" --sources 4+3 --model "$out/hrp2.model" --out "$out/primitives.table" \
  --summary "$out/train_summary.json"
$W table check "$out/primitives.table"
echo "==== 3. plan: drawer at 2.6 m, object 0.20 m deep; goal jumps to 3.1 m at t = 1.5 s"
$W plan --table "$out/primitives.table" --model "$out/hrp2.model" --distance 2.6 --depth 0.2 \
  --jump-at 1.5 --jump-to 3.1 --out "$out/plan"
echo "==== 4. walking pattern generator, 0.3 m/s, 10 s"
$W wpg --vx 0.3 --duration 10 --out "$out/wpg"
echo "==== 5. simulation: half-sitting, 10 s"
$W sim --posture half-sitting --duration 10 --out "$out/sim"
echo "==== 6. firmware control loop, mock HAL, 3 s real time"
build/host/firmware/app/walkreach-controller --hal mock --seconds 3
echo "==== outputs in $out/: tables, demos, plan/, wpg/, sim/ (metrics.json, log, PNG plots)"
