#!/usr/bin/env python3
"""Verdict of tests/vcan/can_story.sh (see there). The task is judged on the simulation's
ground truth (walkreach-virtual-robot's report: its own fall detection, grasp, hand and object
positions), the sequence on the node-bus frames decoded by the project's layouts
(docs/walkreach.dbc), and the ZMP the controller computed from the F/T sensor nodes
(TELEMETRY) against the simulation's own (truth.csv), matched by wall-clock time."""
import bisect
import json
import os
import re
import struct
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work = sys.argv[1]
ctrl = open(os.path.join(work, "ctrl.out")).read()
sim = json.load(open(os.path.join(work, "sim.json")))
log = os.path.join(work, "node.log")
status = can_check.status_frames(log)
rejects = can_check.reject_frames(log)
errors = []
STATES = {0: "idle", 1: "standing", 2: "moving", 3: "stopped", 4: "walking", 5: "reaching", 6: "holding", 7: "returning"}


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)


# ---- the simulation's own report ---------------------------------------------------------
ode, task = sim.get("ode", {}), sim.get("task", {})
check(sim.get("robot") == "ode", "the virtual robot ran the ODE HRP-2")
check(not ode.get("fell", True) and task.get("fall_time_s") is None,
      "no fall (min waist height %.3f m, max trunk tilt %.3f rad)" % (ode.get("min_waist_height", 0), ode.get("max_trunk_tilt", 0)))
check(task.get("placements") == 2, "two goals placed the cabinet (the first and the re-plan): %s" % task.get("placements"))
check(task.get("goal_sequence") == 3, "the cabinet is the re-planned goal's (sequence %s)" % task.get("goal_sequence"))
he, oe = task.get("hand_error_handle_m"), task.get("object_closest_m")
check(task.get("handle_grasped") is True and he is not None and he <= 0.02,
      "the handle grasped, left hand %s mm from it" % (None if he is None else round(1e3 * he, 1)))
check((task.get("drawer_opening_m") or 0) >= 0.10, "the drawer opened %.3f m (>= 0.10)" % (task.get("drawer_opening_m") or 0))
check(oe is not None and oe <= 0.02, "the object reached: right hand within %s mm of it (<= 20)" %
      (None if oe is None else round(1e3 * oe, 1)))
# The goal's frame, as the world and the controller took it: the true pelvis when the virtual
# robot saw the goal against the controller's odometry when it accepted it. A goal is relative
# to the pelvis at the moment it arrives; a world that took it at another moment (a backlog of
# drive frames handled before the node bus) puts the cabinet elsewhere than the plan does.
accepted = {int(g): (float(x), float(y)) for g, x, y in
            re.findall(r"goal (\d+) accepted: .*?odometry pelvis ([-0-9.]+) ([-0-9.]+) m", ctrl)}
for r in task.get("placement_log", []):
    g, (px, py) = r["goal_sequence"], r["pelvis_at_goal"][:2]
    if g in accepted:
        gap = ((accepted[g][0] - px) ** 2 + (accepted[g][1] - py) ** 2) ** 0.5
        check(gap <= 0.02, "goal %d: the world placed it from the pelvis %.1f mm from where the controller's odometry "
              "had it (<= 20)" % (g, 1e3 * gap))
    else:
        check(False, "goal %d placed the cabinet but the controller did not report accepting it" % g)
for s in sim.get("sensor_nodes", []):
    print("sensor node %(name)s (node %(node)d, bus %(bus)d): %(samples_sent)d samples sent, %(samples_refused)d refused" % s)

# ---- the frames --------------------------------------------------------------------------
seq = []
for s in status:
    name = STATES.get(s["state"], str(s["state"]))
    if not seq or seq[-1] != name:
        seq.append(name)
print("STATUS states:", " -> ".join(seq))
want = ["standing", "walking", "reaching", "holding", "returning", "standing"]
it = iter(seq)
check(all(w in it for w in want), "STATUS shows standing -> walking -> reaching -> holding -> returning -> standing")
steps = max((struct.unpack("<BBBBHBB", d)[3] for _, _, d in can_check.frames(log, 0x190) if len(d) == 8), default=0)
check(steps >= 6, "STATUS step index reached %d" % steps)
first = [r for r in rejects if r["seq"] == 1]
check(first and first[0]["reason"] == 21, "the goal before any table refused: not_ready (21), got %s" %
      [r["reason"] for r in first])
bad = [r for r in rejects if r["seq"] == 4]
check(bad and bad[0]["reason"] == 1, "the bad goal refused: non_finite (1), got %s" % [r["reason"] for r in bad])
after_bad = [s for s in status if bad and s["t"] > bad[0]["t"]]
check(after_bad and all(STATES.get(s["state"]) == "standing" and s["seq"] == 3 for s in after_bad),
      "after the bad goal the robot keeps standing on goal 3 (%d STATUS frames)" % len(after_bad))
m = re.search(r"walk: state (\w+), (\d+) steps, (\d+) replans", ctrl)
check(m is not None and int(m.group(3)) == 1, "the controller re-planned once (%s)" % (m.group(0) if m else "no summary"))
check("primitive flash refused: model_mismatch" in ctrl, "the primitive table before its model refused: model_mismatch")
check("model table activated" in ctrl and "primitive table activated" in ctrl, "the flashed model and primitive tables activated")
check(re.search(r"walk: bound to the model table of slot A \(30 joints, model [0-9a-f]{16}\) and the primitive table of slot A", ctrl)
      is not None, "the walking controller bound to both flashed tables")

# ZMP from the CAN sensor nodes (TELEMETRY, pelvis frame) against the simulation's own
tel = []
for t, _, d in can_check.frames(log, 0x390):
    if len(d) == 8:
        x, y, _, _ = struct.unpack("<hhHH", d)
        if x != -32768:
            tel.append((t, 1e-4 * x, 1e-4 * y))
truth = []
for line in open(os.path.join(work, "truth.csv")).readlines()[1:]:
    w, _, x, y, fz = (float(v) for v in line.split(",")[:5])
    if fz > 50.0:
        truth.append((w, x, y))
times = [r[0] for r in truth]
diffs = []
for t, x, y in tel:
    i = bisect.bisect_left(times, t)
    best = min((j for j in (i - 1, i) if 0 <= j < len(truth)), key=lambda j: abs(times[j] - t), default=None)
    if best is not None and abs(times[best] - t) <= 0.003:
        diffs.append(((x - truth[best][1]) ** 2 + (y - truth[best][2]) ** 2) ** 0.5)
diffs.sort()
check(len(tel) > 100, "TELEMETRY carried the ZMP in %d frames" % len(tel))
if diffs:
    med, p95 = diffs[len(diffs) // 2], diffs[int(0.95 * (len(diffs) - 1))]
    print("ZMP (CAN sensors, controller) against the simulation's: %d matched frames, median %.1f mm, p95 %.1f mm" %
          (len(diffs), 1e3 * med, 1e3 * p95))
    # matched by wall-clock time: valid natively, where the controller reads each period's
    # sample in the next tick; behind an emulator the two clocks drift apart by periods
    if os.environ.get("WALKREACH_VCAN_EMULATED") == "1":
        print("emulated controller: the ZMP match is reported, not judged")
    else:
        check(med <= 0.01, "ZMP from the CAN sensor nodes within 10 mm of the simulation's (median)")
else:
    check(False, "no TELEMETRY frame matched a simulation period")

# frames: nothing lost between the ends, sensor frames included
nums = can_check.controller_numbers(ctrl)
sensor_rx = sum(int(v) for v in re.findall(r"sensor node [^:]+: \d+ samples, (\d+) frames", ctrl))
print("sensor frames: sent %d (send dropped %d), received %d" %
      (sim.get("sensor_frames_sent", 0), sim.get("sensor_frames_send_dropped", 0), sensor_rx))
check(sim.get("sensor_frames_sent", 0) > 0 and sim.get("sensor_frames_sent") == sensor_rx,
      "every sensor frame sent was received")
emulated = os.environ.get("WALKREACH_VCAN_EMULATED") == "1"
if not emulated:
    check(sim.get("sensor_frames_send_dropped", 0) == 0, "no sensor frame refused by a full send queue")
can_check.judge_frames(sim, [nums], check, emulated)
can_check.judge_allocations([nums], check)
for b in sim["buses"]:
    print("bus %s: measured load %.1f %%" % (b["name"], 100 * (b["measured_load"] or 0)))
check(all((b["measured_load"] or 0) <= 0.60 for b in sim["buses"]), "every drive bus <= 60 % load, sensor nodes included")
if "period_p99" in nums:
    # The budget of docs/can.md "Timing in UML" (native: p99 <= 7 ms, <= 1 % of the ticks
    # late), reported; judged only with WALKREACH_VCAN_STRICT_TIMING=1, since a loaded CI
    # host stretches UML's periods (timing is a benchmark's to judge, not a test's).
    late_share = nums["late"] / max(1, nums["ticks"])
    print("tick period median %d us, p99 %d us, p99.9 %d us, max %.0f us; over 6 ms %d of %d; late ticks (>1 ms) %d "
          "(%.2f %%), missed deadlines %d%s" % (nums["period_median"], nums["period_p99"], nums["period_p999"],
                                                nums["period_max"], nums["over_6ms"], nums["ticks"], nums["late"],
                                                100 * late_share, nums["missed"], " (emulated controller)" if emulated else ""))
    if os.environ.get("WALKREACH_VCAN_STRICT_TIMING") == "1" and not emulated:
        check(nums["period_p99"] <= 7000 and late_share <= 0.01, "tick period p99 <= 7 ms and <= 1 % late (strict)")
sys.exit(1 if errors else 0)
