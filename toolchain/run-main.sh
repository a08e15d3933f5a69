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
#   7. the training loop of the paper's Sec. 4.3: the demonstrations' goals walked in the
#      closed loop in ODE, the feasible runs kept, the optimized primitives and the naive
#      baseline's full-body tables learned from them     (walkreach train-loop)
#   8. the walk to the drawer in the ODE simulation on the optimized primitives: the whole
#      closed loop (planner, synthesis, WPG, dynamic filter, IK) open loop on the servos,
#      on a default goal and on a goal that jumps mid-walk; key metrics printed
#                                                         (walkreach sim --distance)
#   9. the paper's comparison on 6 novel goals: ours against the naive baseline, report
#      with the paper's numbers                          (walkreach eval --quick)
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
echo "==== 7. the training loop (paper Sec. 4.3): the demonstrations' goals walked in the closed loop, the feasible runs kept, the optimized primitives and the naive baseline learned from them (cached)"
$W train-loop --demos "$out/demos" --model "$out/hrp2.model" --out "$out/training" --jobs "$(nproc)" 2>&1 | grep -v "runs \["
echo "==== 8. the walk to the drawer on the optimized primitives: 2.6 m, object 0.20 m deep; then a goal that jumps from 2.6 m to 3.1 m at t = 2 s"
walk_summary() {
  python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1] + "/metrics.json"))
print("  states:", " -> ".join(m["state_sequence"]), "| fell:", m["fell"], "at", m["fall_time_s"], "s")
print("  steps executed [m]:", " ".join("%.3f" % v for v in m["steps_m"]))
print("  steps planned  [m]:", " ".join("%.3f" % v for v in m["planned_steps_m"]))
off = [1e3 * (a - b) for a, b in zip(m["landings_x_m"], m["planned_landings_x_m"])]
print("  landings minus planned footsteps [mm]:", " ".join("%+.1f" % v for v in off))
h = m["hand_error_m"]
print("  hand errors [mm]: handle %s, object %s | drawer opened [m]: %s | replans: %d" % (
    "%.1f" % (1e3 * h["handle"]) if h["handle"] is not None else "none",
    "%.1f" % (1e3 * h["object"]) if h["object"] is not None else "none", m["drawer_opening_m"], m["replans"]))
w = m["peaks_by_state"].get("walking", {})
print("  while walking: ankle pitch peak %.0f N m (paper's limit 30), GRF peak %.0f N (limit 800)" % (
    w.get("ankle_pitch_torque_peak_Nm", 0.0), w.get("grf_peak_N", 0.0)))
print("  ZMP multibody vs WPG reference, median [mm]:", m["zmp_multibody_error_median_mm"], "| tick [us]:", m["tick_us"])
PY
}
$W sim --distance 2.6 --depth 0.2 --model "$out/hrp2.model" --table "$out/training/primitives.table" --out "$out/walk" --no-plots
walk_summary "$out/walk"
$W sim --distance 2.6 --depth 0.2 --jump-at 2.0 --jump-to 3.1 --model "$out/hrp2.model" --table "$out/training/primitives.table" \
  --out "$out/walk_jump" --no-plots
walk_summary "$out/walk_jump"
echo "==== 9. the paper's comparison, --quick (6 novel goals; the whole evaluation: README \"Evaluation\")"
$W eval --quick --training "$out/training" --out "$out/eval" --jobs "$(nproc)" 2>&1 | grep -v "evaluation \["
echo "==== outputs in $out/: tables, demos, plan/, wpg/, sim/ (metrics.json, log, PNG plots), training/ (training_loop.json, the optimized and naive tables), walk/ and walk_jump/ (metrics.json, log.csv, frames.csv), eval/report.md"
