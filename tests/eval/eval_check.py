#!/usr/bin/env python3
"""Recomputes the evaluation's figures from the runs' own files (docs/eval.md "Tests").

usage: eval_check.py DIR   (the directory eval_test.sh filled)

Independent of the C++ aggregation: Table 1, the task counts, Fig. 9, 14, 15 and 16 are
recomputed here from every run's metrics.json; one run's ankle-pitch peak from its log.csv
(the per-tick joint torques); the training loop's kept runs from the documented criteria
on its runs' metrics.json; the merged shards against the unsharded run; the goals against
the paper's ranges.
"""
import csv
import json
import math
import os
import statistics
import sys

fails = []


def check(ok, what):
    if not ok:
        fails.append(what)
        print("FAIL:", what)


def load(path):
    with open(path) as f:
        return json.load(f)


def near(a, b, tol=1e-9):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def median(v):
    return statistics.median(v) if v else None


def main(d):
    full = os.path.join(d, "full")
    r = load(os.path.join(full, "results.json"))
    merged = load(os.path.join(d, "merged", "results.json"))
    check(merged == r, "the merged shards' results.json differs from the unsharded run's")
    cfg = load(os.path.join(full, "eval.json"))
    goals = cfg["goals"]

    # the goals: six, in the paper's ranges, two per speed third, thirds ordered by step1;
    # the reach and the distance from the optimized table's planner regression
    tl = load(os.path.join(d, "training", "training_loop.json"))
    pl = tl["optimized_table"]["summary"]["planner"]
    check(len(goals) == 6, "--quick has 6 goals")
    for g in goals:
        check(0.505 <= g["step1_m"] <= 0.561 and 0.163 <= g["step2_m"] <= 0.359 and 0.124 <= g["depth_m"] <= 0.273,
              "goal %d outside the paper's ranges" % g["id"])
        reach = pl["reach0_m"] + pl["reach_per_depth"] * g["depth_m"] + pl["reach_per_step_m"] * g["step2_m"]
        check(near(g["reach_m"], reach), "goal %d: reach not the planner's regression" % g["id"])
        check(near(g["distance_m"], 2 * g["step1_m"] + g["step2_m"] + reach - g["depth_m"] + pl["drawer_pull_m"]),
              "goal %d: distance not from its parameters" % g["id"])
    for k in range(3):
        check(sum(1 for g in goals if g["third"] == k) == 2, "third %d has 2 goals" % k)
    check(max(g["step1_m"] for g in goals if g["third"] == 0) <= min(g["step1_m"] for g in goals if g["third"] == 2),
          "the slow third walks shorter steps than the fast")

    # every run, from its own metrics.json
    runs = {}
    for e in r["runs"]:
        m = load(os.path.join(full, "runs", e["id"], "metrics.json"))
        runs[e["id"]] = (e, m)
        check(e["fell"] == m["fell"], e["id"] + ": fell")
    modes = ["ours", "ours_demo", "naive_3+2", "naive_4+3", "naive_5+4"]
    for mode in modes:
        main_runs = [(e, m) for e, m in runs.values() if e["mode"] == mode and e["filter"] == "legs"]
        check(len(main_runs) == 6, mode + ": one run per goal")
        falls, walking, walked, not_run = [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]
        for e, m in main_runs:
            third = goals[e["goal"]]["third"]
            fall_stop = m.get("fell_by") == "controller"  # the controller's fall detection: a fall, not a fault
            ran = m["goal_verdict"] == "none" and m["tick_errors"] == 0 and (m["state_sequence"][-1] != "stopped"
                                                                            or fall_stop)
            if not ran:
                not_run[third] += 1
                continue
            walked[third] += 1
            falls[third] += 1 if m["fell"] else 0
            fall_state = m["state_sequence"][-2] if fall_stop else m["state_sequence"][-1]
            walking[third] += 1 if m["fell"] and fall_state == "walking" else 0
        check(r["table1"][mode]["falls_while_walking"] == walking, mode + ": Table 1 falls while walking")
        check(r["table1"][mode]["runs"] == walked and r["table1"][mode]["not_run"] == not_run, mode + ": Table 1 runs")
        if mode == "ours":
            check(r["goals_met"]["ours_no_falls"] == (sum(falls) == 0 and sum(not_run) == 0), "goals_met: ours_no_falls")
        check(r["table1"][mode]["falls"] == falls, "%s: Table 1 falls %s, recomputed %s" % (mode, r["table1"][mode]["falls"], falls))
        ok = [(e, m) for e, m in main_runs if m["goal_verdict"] == "none" and m["tick_errors"] == 0
              and (m["state_sequence"][-1] != "stopped" or m.get("fell_by") == "controller")]
        if mode.startswith("naive"):
            check(r["task"][mode] is None, mode + ": no reach to measure")
        else:
            check(r["task"][mode]["reached"] == sum(1 for e, m in ok if m["reached"]), mode + ": reached count")
        ankle = [m["peaks_by_state"]["walking"]["ankle_pitch_torque_peak_Nm"] for e, m in ok if "walking" in m["peaks_by_state"]]
        grf = [m["peaks_by_state"]["walking"]["grf_peak_N"] for e, m in ok if "walking" in m["peaks_by_state"]]
        check(near(r["fig15"][mode]["max_Nm"], max(ankle) if ankle else None), mode + ": Fig. 15 max")
        check(near(r["fig16"][mode]["max_N"], max(grf) if grf else None), mode + ": Fig. 16 max")
        if mode == "ours":
            check(r["goals_met"]["grf_below_800N"] == (max(grf) < 800.0), "goals_met: grf")
            check(r["goals_met"]["ankle_pitch_below_30Nm"] == (max(ankle) < 30.0), "goals_met: ankle")
        stds = [v for e, m in ok for v in (m["zmp_lateral_std_by_stance_mm"] or [])]
        check(near(r["fig14"][mode]["median_mm"], median(stds)), mode + ": Fig. 14 median")
        check(r["fig14"][mode]["intervals"] == len(stds), mode + ": Fig. 14 intervals")
    # Fig. 9: executed against planned steps and reach, ours, from metrics.json
    step_err, reach_err = [], []
    for e, m in runs.values():
        if e["mode"] != "ours" or e["filter"] != "legs" or m["fell"] or m["goal_verdict"] != "none" \
                or m["tick_errors"] != 0 or m["state_sequence"][-1] == "stopped":
            continue
        step_err += [1e3 * abs(a - b) for a, b in zip(m["steps_m"], m["planned_steps_m"])]
        if m["reach_distance_m"] is not None and m["planned_reach_m"] is not None:
            reach_err.append(1e3 * abs(m["reach_distance_m"] - m["planned_reach_m"]))
    check(r["fig9"]["step_error_mm"]["count"] == len(step_err), "Fig. 9 step count")
    check(near(r["fig9"]["step_error_mm"]["max"], max(step_err) if step_err else None), "Fig. 9 step max")
    check(near(r["fig9"]["reach_error_mm"]["median"], median(reach_err)), "Fig. 9 reach median")

    # one run's walking ankle-pitch peak from its log.csv (per tick, both ankles, state walking)
    log = os.path.join(full, "runs", "g00_ours", "log.csv")
    with open(log) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        peak = 0.0
        for row in rows:
            if row["state"] == "1":
                peak = max(peak, abs(float(row["tau.RLEG_JOINT4"])), abs(float(row["tau.LLEG_JOINT4"])))
    m = runs["g00_ours"][1]
    check(near(peak, m["peaks_by_state"]["walking"]["ankle_pitch_torque_peak_Nm"], 1e-9),
          "g00_ours: ankle peak from log.csv %.6f vs metrics %.6f" % (peak, m["peaks_by_state"]["walking"]["ankle_pitch_torque_peak_Nm"]))
    check(not os.path.exists(os.path.join(full, "runs", "g01_ours", "log.csv")), "only the Fig. 11 runs keep their logs")

    # the training loop: the kept runs follow the documented criteria, on their own metrics
    check(tl["runs"] == 30, "the training loop walks 10 trials x 3 scalings")
    kept = 0
    for ex in tl["examples"]:
        m = load(os.path.join(ex["run"], "metrics.json"))
        walking = m["peaks_by_state"].get("walking", {})
        feasible = (not m["fell"]) and m["leg_torque_saturated_steps"] == 0 and walking.get("grf_peak_N", 1e9) <= 800.0 \
            and m["tick_errors"] == 0 and m["state_sequence"][-1] != "stopped" and m["goal_verdict"] == "none"
        check(feasible == ex["kept"], "training run %s: kept %s, criteria say %s" % (ex["run"], ex["kept"], feasible))
        kept += 1 if feasible else 0
        check(m["goal_verdict"] == "none", "training run %s refused its goal" % ex["run"])
    check(tl["kept"] == kept and r["training"]["kept"] == kept, "kept count")
    executed = sorted(f for f in os.listdir(os.path.join(d, "training", "executed")) if f.endswith(".csv"))
    check(len(executed) == kept, "one executed demonstration per kept run")

    # the report states the figures of results.json
    with open(os.path.join(full, "report.md")) as f:
        report = f.read()
    for mode in modes:
        t = r["table1"][mode]["falls"]
        check("| %s |" % mode in report and "%d / %d / %d" % tuple(t) in report, "report: Table 1 row of " + mode)
    for png in ["table1.png", "fig4_q.png", "fig9_errors.png", "fig11_zmp_x.png", "fig13_steps.png",
                "fig14_zmp_lateral.png", "fig15_ankle.png", "fig16_grf.png"]:
        check(os.path.getsize(os.path.join(full, png)) > 1000, png + " drawn")
    print("eval_check: %d failures" % len(fails))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
