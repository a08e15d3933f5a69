#!/usr/bin/env python3
"""Verdict and figures of tests/vcan/can_soak.sh (see there); writes WORK/soak.json.

    can_check_soak.py WORK MINUTES OUTCOME SECONDS_RUN

Judged: the soak ran its whole time (OUTCOME "completed": no stop, every state came); no
fall (the virtual robot's ground truth); every goal sent accepted and placed by the virtual
robot; no heap allocation in the tick loop; no frame lost; every bus <= 60 % load.
Reported: the goals reached (handle grasped within 2 cm and the right hand within 2 cm of
the object, on the virtual robot's record of each placement; the evaluation judges reach
accuracy, docs/eval.md), the hand errors, the odometry's drift against the true pelvis at
each goal, the tick timing (late ticks, missed deadlines), frames and bus loads."""
import csv
import json
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work, minutes, outcome, seconds_run = sys.argv[1], float(sys.argv[2]), sys.argv[3], float(sys.argv[4])
ctrl = open(os.path.join(work, "ctrl.out")).read()
sim = json.load(open(os.path.join(work, "sim.json")))
nums = can_check.controller_numbers(ctrl)
goals = list(csv.DictReader(open(os.path.join(work, "goals.csv"))))
emulated = os.environ.get("WALKREACH_VCAN_EMULATED") == "1"
errors = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)


task = sim.get("task", {})
log = {p["goal_sequence"]: p for p in task.get("placement_log", [])}
accepted = {int(m[0]): (float(m[1]), float(m[2]), float(m[3])) for m in re.findall(
    r"goal (\d+) accepted: .*odometry pelvis (-?[\d.]+) (-?[\d.]+) m, yaw (-?[\d.]+) rad", ctrl)}
sent = [int(g["sequence"]) for g in goals]
replaced = {int(g["replan_of"]) for g in goals if g["replan_of"]}
walked_to = [s for s in sent if s not in replaced]
check(outcome == "completed", "the soak ran its %.0f min (%s)" % (minutes, outcome))
check(not sim["ode"]["fell"], "no fall (%d goals, %d re-plans%s)" % (
    len(walked_to), len(replaced), "" if not sim["ode"]["fell"] else
    ", fell at %.1f s simulated" % (sim.get("task", {}).get("fall_time_s") or float("nan"))))
if outcome != "completed":  # the goal the soak stopped in has no outcome of its own to report
    walked_to = walked_to[:-1]
check(all(s in accepted for s in sent), "every goal sent was accepted (%d of %d)" % (sum(s in accepted for s in sent), len(sent)))
check(all(s in log for s in sent), "every goal placed the cabinet in the simulation (%d of %d)" %
      (sum(s in log for s in sent), len(sent)))

# Odometry drift: the controller's pelvis (odometry frame, from the stance foot and the IMU,
# docs/control.md "Frames") against the simulation's true pelvis at each goal's arrival; the
# two frames coincide at the start (the robot starts at the world origin, facing x).
drift = []
for s in sent:
    if s in accepted and s in log:
        o, t = accepted[s], log[s]["pelvis_at_goal"]
        drift.append(dict(sequence=s, walked_m=math.hypot(t[0], t[1]), position_m=math.hypot(o[0] - t[0], o[1] - t[1]),
                          yaw_rad=abs(math.remainder(o[2] - t[2], 2 * math.pi))))
results = []
for s in walked_to:
    p = log.get(s)
    if p is None:
        continue
    results.append(dict(sequence=s, grasped=p["handle_grasped"], handle_m=p["hand_error_handle_m"],
                        object_m=p["object_closest_m"], drawer_m=p["drawer_opening_m"]))
reached = [o for o in results if o["grasped"] and o["handle_m"] is not None and o["handle_m"] <= 0.02 and
           o["object_m"] is not None and o["object_m"] <= 0.02]
missed = [o for o in results if o not in reached]
print("goals reached (handle grasped <= 2 cm and object <= 2 cm): %d of %d; missed: %s" %
      (len(reached), len(walked_to), ", ".join("goal %d (handle %s, object %s)" % (
          o["sequence"], "-" if o["handle_m"] is None else "%.0f mm" % (1e3 * o["handle_m"]),
          "-" if o["object_m"] is None else "%.0f mm" % (1e3 * o["object_m"])) for o in missed) or "none"))
can_check.judge_allocations([nums], check)
can_check.judge_frames(sim, [nums], check, emulated)
check(all((b["measured_load"] or 0) <= 0.60 for b in sim["buses"]), "every drive bus <= 60 % load")


def stats(values):
    v = sorted(values)
    return None if not v else dict(median=v[len(v) // 2], max=v[-1], last=values[-1])


figures = dict(
    minutes=minutes, minutes_run=seconds_run / 60, outcome=outcome, goals=len(walked_to), replans=len(replaced), reached=len(reached), fell=sim["ode"]["fell"],
    sim_time_s=sim["ode"]["sim_time"],
    handle_error_m=stats([o["handle_m"] for o in results if o["handle_m"] is not None]),
    object_error_m=stats([o["object_m"] for o in results if o["object_m"] is not None]),
    drift_position_m=stats([d["position_m"] for d in drift]), drift_yaw_rad=stats([d["yaw_rad"] for d in drift]),
    walked_m=drift[-1]["walked_m"] if drift else None,
    ticks=nums.get("ticks"), late_ticks=nums.get("late"), missed_deadlines=nums.get("missed"),
    period_us=dict(median=nums.get("period_median"), p99=nums.get("period_p99"), p999=nums.get("period_p999"),
                   max=nums.get("period_max")),
    heap_allocations=nums.get("allocations"),
    tpdo=dict(sent=sim["tpdo_sent"], received=nums.get("tpdo_received")),
    rpdo=dict(sent=nums.get("rpdo_sent"), received=sim["rpdo_received"]),
    sensor_frames=dict(sent=sim.get("sensor_frames_sent"),
                       received=sum(int(v) for v in re.findall(r"sensor node [^:]+: \d+ samples, (\d+) frames", ctrl))),
    bus_load_measured=[b["measured_load"] for b in sim["buses"]],
    emulated=emulated, per_goal_drift=drift, per_goal=results)
with open(os.path.join(work, "soak.json"), "w") as f:
    json.dump(figures, f, indent=1)
print("soak: %(goals)d goals (%(replans)d re-plans), %(reached)d reached, %(minutes_run).1f of %(minutes).0f min, "
      "%(sim_time_s).0f s simulated"
      % figures)
for k in ("handle_error_m", "object_error_m", "drift_position_m", "drift_yaw_rad"):
    print("%s: %s" % (k, figures[k]))
print("walked %.1f m; ticks %s, late %s, missed deadlines %s; period %s; heap allocations %s" %
      (figures["walked_m"] or 0, figures["ticks"], figures["late_ticks"], figures["missed_deadlines"],
       figures["period_us"], figures["heap_allocations"]))
sys.exit(1 if errors else 0)
