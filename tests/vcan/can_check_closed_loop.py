#!/usr/bin/env python3
"""Verdict of tests/vcan/can_closed_loop.sh (see there). Prints the measured figures."""
import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work, cli = sys.argv[1], sys.argv[2]
ctrl = open(os.path.join(work, "ctrl.out")).read()
sim = json.load(open(os.path.join(work, "sim.json")))
log = os.path.join(work, "node.log")
status = can_check.status_frames(log)
rejects = can_check.reject_frames(log)
nums = can_check.controller_numbers(ctrl)
errors = []

def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)

# Goals accepted and reported in STATUS (goal_sequence, has_goal flag).
check("goal 7 accepted" in ctrl, "cansend goal 7 accepted by the controller")
check(any(s["seq"] == 7 and s["flags"] & 1 for s in status), "STATUS reports goal 7")
if cli != "-":
    check(any(s["flags"] & 1 and s["seq"] not in (7, 80) and s["seq"] < 1000 for s in status),
          "STATUS reports the walkreach goal")
check(any(s["seq"] == 80 for s in status), "goal 80 after the flood accepted (last STATUS sequences %s, last rejects %s)" %
      (sorted({s["seq"] for s in status[-50:]}), [(r["reason"], r["seq"]) for r in rejects[-3:]]))

# Posture change executed by the simulated robot.
q = {j["name"]: j["q"] for j in sim["joints"]}
check(abs(q["RARM_JOINT0"] + 0.7) < 0.01 and abs(q["RARM_JOINT3"] + 1.2) < 0.01 and abs(q["HEAD_JOINT1"] - 0.3) < 0.01,
      "reach_ready posture reached: RARM_JOINT0 %.4f, RARM_JOINT3 %.4f, HEAD_JOINT1 %.4f" %
      (q["RARM_JOINT0"], q["RARM_JOINT3"], q["HEAD_JOINT1"]))
check(abs(q["RLEG_JOINT3"] - 0.8727) < 0.01, "legs still half-sitting")

# Bad input: each rejected with a REJECT frame naming the reason.
reasons = {r["reason"] for r in rejects}
for code, what in [(16, "wrong DLC"), (17, "unknown id"), (1, "NaN"), (2, "distance out of range"),
                   (4, "depth out of range"), (20, "bad posture argument"), (18, "flood rate limited")]:
    check(code in reasons, "%s rejected with reason %d" % (what, code))
flood_rejects = [r for r in rejects if r["reason"] == 18]
check(max([r["total"] for r in rejects] or [0]) > 20000, "reject_total counts the flood (%d)" %
      max([r["total"] for r in rejects] or [0]))
# At most one REJECT frame per tick: the flood does not turn into a reply flood.
if len(rejects) > 1:
    span = rejects[-1]["t"] - rejects[0]["t"]
    check(len(rejects) <= span / 0.005 + 10, "REJECT frames at most one per tick (%d in %.1f s)" % (len(rejects), span))
check(all(s["state"] in (1, 2) for s in status), "never stopped or faulted (states %s)" % sorted({s["state"] for s in status}))
counters = [s["counter"] for s in status]
gaps = sum(1 for a, b in zip(counters, counters[1:]) if (b - a) % 256 != 1)
check(gaps == 0, "no STATUS frame lost on the node bus (counter gaps %d)" % gaps)

# Period kept (percentiles, late ticks counted), frames lost = 0, bus load.
print("tick period: median %(period_median)d us, p99 %(period_p99)d us, p99.9 %(period_p999)d us, max %(period_max).0f us, "
      "over 6 ms %(over_6ms)d of %(ticks)d; late ticks (>1 ms) %(late)d, missed deadlines %(missed)d" % nums)
# UML's one virtual CPU is a host process: on a loaded host (other builds on the 2 cores)
# it is descheduled for tens of ms. The protocol must ride through that (checked above: no
# fault, no frame lost); the strict period thresholds apply on a quiet host
# (WALKREACH_VCAN_STRICT_TIMING=1), the median always.
strict = os.environ.get("WALKREACH_VCAN_STRICT_TIMING") == "1"
check(4500 <= nums["period_median"] <= 5500, "median period 5 ms +- 0.5 ms")
if strict:
    check(nums["period_p99"] <= 7000, "p99 period <= 7 ms (strict)")
    check(nums["over_6ms"] <= 0.01 * nums["ticks"], "at most 1 % of ticks more than 1 ms late (strict)")
try:
    load = open("/proc/loadavg").read().split()[0]
except OSError:
    load = "?"
print("guest load average %s (the host's load is not visible from inside UML)" % load)
lost_tpdo = sim["tpdo_sent"] - nums["tpdo_received"]
lost_rpdo = nums["rpdo_sent"] - sim["rpdo_received"]
print("frames: TPDO sent %d received %d; RPDO sent %d received %d" %
      (sim["tpdo_sent"], nums["tpdo_received"], nums["rpdo_sent"], sim["rpdo_received"]))
check(lost_tpdo == 0 and lost_rpdo == 0, "frames lost: TPDO %d, RPDO %d" % (lost_tpdo, lost_rpdo))
check(all(b["rx_overflow"] == 0 for b in sim["buses"]), "no kernel receive overflow in the virtual drives")
for (name, measured, computed), b in zip(nums["loads"], sim["buses"]):
    print("bus %s: %d drives, load measured %.1f %% (controller) / %.1f %% (drives), computed worst case %.1f %%" %
          (name, b["drives"], measured, 100 * b["measured_load"], computed))
    check(measured < 60.0 and computed < 60.0, "bus %s under 60 %%" % name)
sys.exit(1 if errors else 0)
