#!/usr/bin/env python3
"""Verdict of tests/vcan/can_ode_closed_loop.sh (see there). The reach_ready targets are read
from the firmware's own tables (firmware/app/postures.hpp over
firmware/model/hrp2_robot.hpp); the simulated joint positions, waist height and fall
flag from walkreach-sim's report. Prints the measured figures."""
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work, postures_hpp, half_sitting_hpp = sys.argv[1], sys.argv[2], sys.argv[3]
ctrl = open(os.path.join(work, "ctrl.out")).read()
sim = json.load(open(os.path.join(work, "sim.json")))
status = can_check.status_frames(os.path.join(work, "node.log"))
nums = can_check.controller_numbers(ctrl)
errors = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)


# reach_ready = half-sitting with the overrides of the reach_ready case.
text = open(half_sitting_hpp).read()
body = re.search(r"kHrp2HalfSitting\[kHrp2JointCount\] = \{(.*?)\};", text, re.S).group(1)
body = re.sub(r"//[^\n]*", "", body)
target = [float(v) for v in body.replace("\n", " ").split(",") if v.strip()]
case = re.search(r"case canopen::PostureId::reach_ready:(.*?)break;", open(postures_hpp).read(), re.S).group(1)
moved = {int(i): float(v) for i, v in re.findall(r"q\[(\d+)\]\s*=\s*(-?[\d.]+)", case)}
for i, v in moved.items():
    target[i] = v
check(len(target) == 30 and len(moved) >= 3, "reach_ready targets read (%d joints moved)" % len(moved))

check(sim.get("robot") == "ode", "walkreach-sim ran the ODE robot")
ode = sim["ode"]
joints = sim["joints"]
check("posture reach_ready started" in ctrl, "controller started the posture change")
check(any(s["flags"] & 16 for s in status), "STATUS reported the posture moving")
# Every drive was enabled (CiA 402 transition 4; the controller disables them on exit).
check(all(j["transitions"] & (1 << 4) for j in joints), "all 30 drives were operation enabled")
# The commanded targets are reach_ready's, and the simulated joints follow them.
cmd_err = max(abs(j["rpdo_target"] - target[i]) for i, j in enumerate(joints))
check(cmd_err < 1e-5, "last RPDO targets = reach_ready (max difference %.2e rad)" % cmd_err)
for i in sorted(moved):
    j = joints[i]
    check(abs(j["q"] - target[i]) < 0.02, "%s simulated %.4f rad, reach_ready %.4f (error %.4f)" %
          (j["name"], j["q"], target[i], j["q"] - target[i]))
arms = [i for i, j in enumerate(joints) if j["name"].startswith(("RARM", "LARM", "HEAD"))]
arm_err = max(abs(joints[i]["q"] - target[i]) for i in arms)
all_err = max(abs(j["q"] - target[i]) for i, j in enumerate(joints))
worst = max(range(30), key=lambda i: abs(joints[i]["q"] - target[i]))
check(arm_err < 0.02, "arm and head joints within 0.02 rad of reach_ready (max error %.4f rad)" % arm_err)
check(all_err < 0.05, "every joint within 0.05 rad of reach_ready (max error %.4f rad, %s)" %
      (all_err, joints[worst]["name"]))
# Standing, not fallen: half-sitting waist height 0.6487 m.
check(not ode["fell"], "the simulated robot did not fall")
check(ode["min_waist_height"] > 0.60 and abs(ode["waist_height"] - 0.6487) < 0.02,
      "waist height %.4f m at the end, min %.4f m (half-sitting 0.6487 m)" % (ode["waist_height"], ode["min_waist_height"]))
check(ode["max_trunk_tilt"] < 0.1, "trunk tilt at most %.4f rad" % ode["max_trunk_tilt"])
# Lockstep: one simulated period per SYNC.
syncs = max(b["syncs"] for b in sim["buses"])
check(ode["physics_steps"] == 5 * ode["periods"] and abs(ode["periods"] - (syncs - 1)) <= 1,
      "lockstep: %d SYNC, %d periods simulated, %d physics steps, %.3f s simulated" %
      (syncs, ode["periods"], ode["physics_steps"], ode["sim_time"]))
print("ODE compute per 5 ms period: mean %.0f us, max %d us" % (ode["period_compute_us_mean"], ode["period_compute_us_max"]))
stops = [s for s in status if s["state"] not in (1, 2)]
check(not stops, "never stopped or faulted (states %s%s)" % (sorted({s["state"] for s in status}),
      ", first stop %.3f s after the first STATUS: fault %d node %d" % (stops[0]["t"] - status[0]["t"], stops[0]["fault"],
                                                                         stops[0]["node"]) if stops else ""))

print("tick period: median %(period_median)d us, p99 %(period_p99)d us, p99.9 %(period_p999)d us, max %(period_max).0f us, "
      "over 6 ms %(over_6ms)d of %(ticks)d; late ticks (>1 ms) %(late)d, missed deadlines %(missed)d" % nums)
strict = os.environ.get("WALKREACH_VCAN_STRICT_TIMING") == "1"
# Under an emulator (the aarch64 build under qemu, inside UML, on a loaded host) the
# controller's tick itself can take longer than 5 ms: the period is reported, the
# functional result judged (WALKREACH_VCAN_EMULATED, set by the test script).
if os.environ.get("WALKREACH_VCAN_EMULATED") == "1":
    print("emulated controller: median period %d us reported, not judged" % nums["period_median"])
else:
    check(4500 <= nums["period_median"] <= 5500, "median period 5 ms +- 0.5 ms")
if strict:
    check(nums["period_p99"] <= 7000, "p99 period <= 7 ms (strict)")
can_check.judge_frames(sim, [nums], check, os.environ.get("WALKREACH_VCAN_EMULATED") == "1")
sys.exit(1 if errors else 0)
