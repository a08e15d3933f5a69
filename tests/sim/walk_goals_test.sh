#!/usr/bin/env bash
# The whole task in the ODE simulation, on a set of goals (docs/control.md "Goal sets"):
# each walk is judged from the simulation's own metrics, not from the controller's word:
#   - no fall, and the controller went standing -> walking -> reaching -> holding ->
#     returning -> standing, back in half-sitting (every joint within 0.02 rad);
#   - the left hand grasped the handle (the simulator's grasp: the gripper closed within
#     4 cm of the handle centre), within 2 cm of it at the grasp, and the drawer opened by
#     at least 10 cm;
#   - the right hand within 2 cm of the object at the end of the reach (the simulator's
#     hand frame to the object's centre);
#   - a goal jump re-plans once;
#   - the controller's odometry within 10 mm of the simulator's pelvis while walking, and
#     its measured ZMP within 2 mm (median) of the simulator's;
#   - with the planner's footsteps (the default, docs/control.md "Footsteps"): every landing
#     within 10 mm of the footstep the controller gave the WPG; the WPG's own footstep
#     placement (--footsteps wpg) is run on one goal and judged without that check.
# The set (docs/control.md "Goal sets"): five goals inside the demonstrations' range
# (2.31-2.90 m), two beyond it that need extra steps, one short of it, a goal jump, a
# lateral offset each way, and the WPG's own footstep placement on one goal.
# What docs/control.md also sets as goals and these walks do not yet meet (the ZMP inside
# the support polygon at every tick, the ankle torque limit, the GRF limit outside the
# walking) is measured in metrics.json and reported in docs/control.md, not asserted here.
set -u
walkreach=$1 urdf=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$walkreach" model build --urdf "$urdf" --out "$dir/hrp2.model" >/dev/null || { echo "FAIL: model build"; exit 1; }
"$walkreach" demos generate --out "$dir/demos" >/dev/null || { echo "FAIL: demos"; exit 1; }
"$walkreach" train --demos "$dir/demos" --sources 4+3 --model "$dir/hrp2.model" --out "$dir/prim.table" >/dev/null \
  || { echo "FAIL: train"; exit 1; }
tables=(--model "$dir/hrp2.model" --table "$dir/prim.table")

# name | goal options | what to judge (planned: the whole task and the landings on the planned footsteps;
# full: the whole task; jump: the whole task, the landings and one re-plan)
goals=(
  "d2.4|--distance 2.4 --depth 0.15|planned"
  "d2.5|--distance 2.5 --depth 0.18|planned"
  "d2.6|--distance 2.6 --depth 0.20|planned"
  "d2.8|--distance 2.8 --depth 0.25|planned"
  "d2.9|--distance 2.9 --depth 0.27|planned"
  "d3.0_beyond|--distance 3.0 --depth 0.20|planned"
  "d3.4_beyond|--distance 3.4 --depth 0.15|planned"
  "d2.3_short|--distance 2.3 --depth 0.12|planned"
  "right0.1|--distance 2.6 --depth 0.20 --lateral -0.1|planned"
  "left0.1|--distance 2.6 --depth 0.20 --lateral 0.1|planned"
  "jump|--distance 2.6 --depth 0.20 --jump-at 2.0 --jump-to 3.1|jump"
  "d2.6_wpg|--distance 2.6 --depth 0.20 --footsteps wpg|full"
)
run_goal() {
  local name=$1 opts=$2
  # shellcheck disable=SC2086
  "$walkreach" sim $opts "${tables[@]}" --out "$dir/$name" --no-plots >"$dir/$name.out" 2>&1
  echo $? >"$dir/$name.rc"
}
# two at a time (2 cores)
for ((i = 0; i < ${#goals[@]}; i += 2)); do
  for ((j = i; j < i + 2 && j < ${#goals[@]}; ++j)); do
    IFS='|' read -r name opts judge <<<"${goals[$j]}"
    run_goal "$name" "$opts" &
  done
  wait
done
for g in "${goals[@]}"; do
  IFS='|' read -r name opts judge <<<"$g"
  [ "$(cat "$dir/$name.rc")" = "0" ] || { fail "$name: exit $(cat "$dir/$name.rc"): $(tail -3 "$dir/$name.out")"; continue; }
  python3 - "$dir/$name/metrics.json" "$name" "$judge" "$dir/$name/log.csv" <<'PY' || fails=$((fails + 1))
import csv, json, sys
m = json.load(open(sys.argv[1]))
name, judge = sys.argv[2], sys.argv[3]
log = list(csv.DictReader(open(sys.argv[4])))
walking = [r for r in log if r["state"] == "1"]
odometry_error = max(((float(r["odometry_base.x"]) - float(r["base.x"])) ** 2 +
                      (float(r["odometry_base.y"]) - float(r["base.y"])) ** 2) ** 0.5 for r in walking)
bad = []
def need(ok, what):
    if not ok:
        bad.append(what)
need(m["fell"] is False, "fell at %s s" % m["fall_time_s"])
need(m["state_sequence"] == ["standing", "walking", "reaching", "holding", "returning", "standing"],
     "states %s" % m["state_sequence"])
need(m["back_in_half_sitting"] is True, "not back in half-sitting (largest joint error %s rad)" % m["final_joint_error_rad"])
need(odometry_error <= 0.010, "odometry %.1f mm from the pelvis while walking" % (1e3 * odometry_error))
# the controller's measured ZMP (its F/T readings on its own kinematics and odometry)
# against the simulator's (the same readings on the ODE bodies' poses), pelvis frame
zc = m["zmp_controller_error_mm"]
need(zc["ticks"] > 1000 and zc["median"] <= 2.0, "controller's measured ZMP %.2f mm (median) from the simulator's over %d ticks" % (
    zc["median"], zc["ticks"]))
if judge in ("planned", "jump"):  # the planner's footsteps (the default)
    landing = [a - b for a, b in zip(m["landings_x_m"], m["planned_landings_x_m"])]
    need(len(m["landings_x_m"]) == len(m["planned_landings_x_m"]), "landings %d for %d planned footsteps" % (
        len(m["landings_x_m"]), len(m["planned_landings_x_m"])))
    need(max(abs(e) for e in landing) <= 0.010, "landings off the plan by %s mm" % " ".join("%.0f" % (1e3 * e) for e in landing))
need(m["handle_grasped"] is True, "handle not grasped (left hand %s m from it)" % m["hand_error_m"]["handle"])
need(m["hand_error_m"]["handle"] is not None and m["hand_error_m"]["handle"] <= 0.02,
     "left hand %s m from the handle at the grasp (<= 0.02)" % m["hand_error_m"]["handle"])
need(m["drawer_opening_m"] is not None and m["drawer_opening_m"] >= 0.10, "drawer opened %s m" % m["drawer_opening_m"])
need(m["hand_error_m"]["object"] is not None and m["hand_error_m"]["object"] <= 0.02,
     "right hand %s m from the object at the end of the reach (<= 0.02)" % m["hand_error_m"]["object"])
if judge == "jump":
    need(m["replans"] == 1, "replans %s" % m["replans"])
# peaks_by_state against the control-rate log: the ticks and ankle pitch peaks of each
# state (the same sensor values, so this checks which state each tick was counted in), the
# largest ankle peak the whole run's, and no state's GRF peak above the whole run's (that
# one also counts the physics steps before the first control tick, which no state has)
names = ["standing", "walking", "reaching", "holding", "returning", "stopped"]
for state, peaks in m["peaks_by_state"].items():
    rows = [r for r in log if names[int(r["state"])] == state]
    ankle = max(max(abs(float(r["tau.RLEG_JOINT4"])), abs(float(r["tau.LLEG_JOINT4"]))) for r in rows) if rows else 0.0
    need(peaks["ticks"] == len(rows), "peaks_by_state %s: %s ticks, the log %d" % (state, peaks["ticks"], len(rows)))
    need(abs(peaks["ankle_pitch_torque_peak_Nm"] - ankle) <= 1e-9,
         "peaks_by_state %s: ankle %s N m, the log %s" % (state, peaks["ankle_pitch_torque_peak_Nm"], ankle))
need(max(p["grf_peak_N"] for p in m["peaks_by_state"].values()) <= m["grf_peak_N"], "a state's GRF peak above the run's")
need(max(p["ankle_pitch_torque_peak_Nm"] for p in m["peaks_by_state"].values()) == m["ankle_pitch_torque_peak_Nm"],
     "ankle peak not the largest per state")
# The reach and the hold stand on both feet: neither foot unloaded (below 50 N, the
# simulator's contact forces) for 0.1 s or more at a stretch. Before the left arm kept
# its grasp configuration, the handle's reaction lifted the left foot for 0.28 s on the
# 2.5 m goal (docs/control.md "Reach", item 4); the goal set's longest span is 0.065 s.
unloaded = longest = 0
for r in log:
    if r["state"] in ("2", "3"):
        unloaded = unloaded + 1 if min(float(r["grf_l.fz"]), float(r["grf_r.fz"])) < 50.0 else 0
        longest = max(longest, unloaded)
need(longest * m["control_period_s"] < 0.1, "a foot unloaded (< 50 N) for %.3f s in the reach or the hold" % (
    longest * m["control_period_s"]))
walk_peaks = m["peaks_by_state"].get("walking", {})
print("%-12s %s | odometry %.1f mm | steps %s | hand errors %s | drawer %.3f m | ankle pitch peak %.0f N m, GRF peak %.0f N"
      " (walking: %.0f N m, %.0f N)" % (
    name, "ok" if not bad else "FAIL: " + "; ".join(bad), 1e3 * odometry_error, " ".join("%.3f" % s for s in m["steps_m"]),
    m["hand_error_m"], m["drawer_opening_m"] or 0.0, m["ankle_pitch_torque_peak_Nm"], m["grf_peak_N"],
    walk_peaks.get("ankle_pitch_torque_peak_Nm", 0.0), walk_peaks.get("grf_peak_N", 0.0)))
sys.exit(1 if bad else 0)
PY
done
[ $fails -eq 0 ] && echo "walk_goals_test: all checks passed"
exit $((fails > 0))
