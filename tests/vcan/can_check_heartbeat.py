#!/usr/bin/env python3
"""Verdict of tests/vcan/can_heartbeat.sh."""
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work = sys.argv[1]
errors = []

def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)

half_sitting = {"RLEG_JOINT3": 0.8727, "LLEG_JOINT2": -0.4538, "RARM_JOINT0": 0.2618, "LARM_JOINT3": -0.5236}
for name, fault, node in (("silent", 1, 13), ("emcy", 2, 20)):
    ctrl = open(os.path.join(work, name + ".ctrl.out")).read()
    sim = json.load(open(os.path.join(work, name + ".sim.json")))
    status = can_check.status_frames(os.path.join(work, name + ".node.log"))
    m = re.search(r"controlled stop at tick (\d+): (\w+), node (\d+)", ctrl)
    check(m is not None and int(m.group(3)) == node, "%s: controlled stop for node %d (%s)" % (name, node, m.group(0) if m else "none"))
    stopped = [s for s in status if s["state"] == 3]
    check(any(s["fault"] == fault and s["node"] == node for s in stopped),
          "%s: STATUS stopped with fault %d node %d" % (name, fault, node))
    if stopped:
        first_stop = stopped[0]["t"]
        resumed = any(s["state"] in (1, 2) and s["t"] > first_stop and s["fault"] == 0 for s in status)
        if name == "silent":  # the drive is still silent: resume refused, the robot stays stopped
            check(not resumed and status[-1]["state"] == 3, "silent: resume refused while the drive is silent")
        else:  # fault reset (15), re-enabled (2, 3, 4), standing again
            check(resumed, "emcy: resume resets the drive fault and clears the stop")
    q = {j["name"]: j["q"] for j in sim["joints"]}
    held = all(abs(q[k] - v) < 0.01 for k, v in half_sitting.items())
    check(held, "%s: the other joints held their posture" % name)
    nums = can_check.controller_numbers(ctrl)
    print("%s: tick period median %d us, p99 %d us; late ticks %d" % (name, nums["period_median"], nums["period_p99"], nums["late"]))
sys.exit(1 if errors else 0)
