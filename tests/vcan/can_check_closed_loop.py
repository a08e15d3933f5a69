#!/usr/bin/env python3
"""Verdict of tests/vcan/can_closed_loop.sh (see there). Prints the measured figures."""
import json
import os
import re
import struct
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work, cli, root = sys.argv[1], sys.argv[2], sys.argv[3]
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

# Posture change executed by the simulated robot: the commanded targets are reach_ready's
# (from the firmware's tables), and every simulated joint sits within its servo's static
# deflection of them (can_check.hold_errors: the command is not seeded from a measurement).
target, moved = can_check.reach_ready_targets(root)
joints = sim["joints"]
check(len(target) == 30 and len(moved) >= 3, "reach_ready targets read (%d joints moved)" % len(moved))
cmd_err = max(abs(j["rpdo_target"] - target[j["name"]]) for j in joints)
check(cmd_err < 1e-5, "last RPDO targets = reach_ready (max difference %.2e rad)" % cmd_err)
check(all(j["transitions"] & (1 << 4) for j in joints), "all 30 drives were operation enabled (CiA 402 transition 4)")
check("posture reach_ready started" in ctrl, "controller started the posture change")
check(any(s["flags"] & 16 for s in status), "STATUS reported the posture moving")
can_check.check_held(check, "reach_ready executed by the simulated robot", sim, target, seeds=0)
for i in moved:
    j = joints[i]
    print("%s simulated %.4f rad, reach_ready %.4f (error %+.1f mrad, tau %.2f N m)" %
          (j["name"], j["q"], target[j["name"]], 1e3 * (j["q"] - target[j["name"]]), j["tau"]))
can_check.judge_ode_robot(sim, check)

# Bad input: each injected frame answered by its own REJECT. The floods produce every
# reason by themselves, so a reason seen anywhere proves nothing: the REJECT frame echoes
# the rejected frame's id, its DLC and the goal sequence (0xFFFF when the frame has none,
# docs/can.md "Node bus"). The script sends one frame at a time, each after the REJECT for
# the one before (the first ones after probe frames 0x7FF, answered before the first bad
# frame), with nothing else sent to the node, and inject.log holds the frames and the
# REJECTs in bus order: the first REJECT after a frame answers it, and its total is the
# previous one plus one (this frame's reject and no other).
expected = {  # frame as sent -> reason, goal sequence echoed, what
    "210#C409": (16, 0xFFFF, "wrong DLC"),
    "123#11": (17, 0xFFFF, "unknown id"),
    "210#008000000000F501": (1, 501, "NaN distance"),
    "210#204E00000000F601": (2, 502, "distance out of range"),
    "210#C4090000E803F701": (4, 503, "depth out of range"),
    "310#0109": (20, 0xFFFF, "bad posture argument"),
}
log_frames = can_check.frames(os.path.join(work, "inject.log"))
sent = [(k, "%03X#%s" % (fid, d.hex().upper())) for k, (_, fid, d) in enumerate(log_frames)
        if "%03X#%s" % (fid, d.hex().upper()) in expected]
check([f for _, f in sent] == list(expected), "the bad frames on the bus, in order (%s)" % [f for _, f in sent])
previous_total = None
for n, (k, frame) in enumerate(sent):
    reason, sequence, what = expected[frame]
    fid = int(frame.split("#")[0], 16)
    dlc = len(bytes.fromhex(frame.split("#")[1]))
    until = sent[n + 1][0] if n + 1 < len(sent) else len(log_frames)
    answers = [d for _, i, d in log_frames[k + 1:until] if i == 0x290 and len(d) == 8]
    if not answers:
        check(False, "%s (%s): answered by a REJECT" % (what, frame))
        continue
    r_reason, r_dlc, r_id, r_seq, r_total = struct.unpack("<BBHHH", answers[0])
    check((r_reason, r_dlc, r_id, r_seq) == (reason, dlc, fid, sequence),
          "%s rejected with reason %d, echoing id 0x%03X, DLC %d, sequence 0x%04X (REJECT: reason %d, id 0x%03X, "
          "DLC %d, sequence 0x%04X)" % (what, reason, fid, dlc, sequence, r_reason, r_id, r_dlc, r_seq))
    check(len(answers) == 1, "%s: one REJECT before the next frame (%d)" % (what, len(answers)))
    if previous_total is not None:
        check(r_total == previous_total + 1, "%s: reject total %d after %d (one reject: this frame)" %
              (what, r_total, previous_total))
    previous_total = r_total

# The goal flood: rate-limited REJECTs echoing goal sequences the goal flood sent, while it
# ran (before the random flood's first frame: the random flood can send a goal frame too).
# can_flood prints its sequence range and the realtime clock of its first and last frame,
# the clock candump stamps the REJECT frames with.
goal_flood = can_check.flood_report(os.path.join(work, "flood.out"))
random_flood = can_check.flood_report(os.path.join(work, "random.out"))
flood_rejects = [r for r in rejects if goal_flood["first_sequence"] is not None and
                 r["reason"] == 18 and r["id"] == 0x210 and r["dlc"] == 8 and
                 goal_flood["first_sequence"] <= r["seq"] <= goal_flood["last_sequence"] and
                 goal_flood["first_at"] <= r["t"] < random_flood["first_at"]]
check(len(flood_rejects) > 0, "goal flood rate limited: %d REJECTs with reason 18 echoing goal flood sequences %d..%d "
      "while it ran" % (len(flood_rejects), goal_flood["first_sequence"], goal_flood["last_sequence"]))
# The REJECT frames' running total is the controller's own count of refused frames, and
# every node-bus frame the controller received got a verdict. How many flood frames it
# receives at all depends on how fast it runs (natively, on a quiet machine, more than
# 20,000 of the 30,000; emulated or on a loaded machine fewer: the kernel queue drops the
# rest and the controller counts those drops), so the check is the accounting: every frame
# the floods sent was refused, accepted, or counted as dropped by the kernel queue.
reject_max = max([r["total"] for r in rejects] or [0])
m = re.search(r"node bus: (\d+) frames received, (\d+) rejected, (\d+) goals accepted", ctrl)
if m:
    received, rejected, accepted = (int(g) for g in m.groups())
    # the REJECT frame's total saturates at 0xFFFF (firmware/canopen/controller_node.cpp); a
    # fast flood got 81,905 refusals on a quiet 2-core host (2026-12-25)
    check(reject_max == min(rejected, 0xFFFF), "the REJECT total on the bus (%d) is the controller's count of refused "
          "frames (%d), saturated at 65535" % (reject_max, rejected))
    check(received - rejected - accepted <= 8, "every received node-bus frame got a verdict: %d received, %d rejected, "
          "%d goals accepted (the rest: accepted commands)" % (received, rejected, accepted))
else:
    check(False, "the controller's node-bus summary line")
m = re.search(r"node bus: (\d+) frames received, (\d+) rejected, (\d+) goals accepted, \d+ tx dropped, (\d+) dropped by "
              r"the kernel queue", ctrl)
if m:
    received, rejected, accepted, kernel_dropped = (int(g) for g in m.groups())
    sent = goal_flood["frames"] + random_flood["frames"]
    accounting = ("the floods are accounted for: %d rejected + %d accepted + %d dropped by the kernel queue >= %d sent "
                  "(%d received by the controller)" % (rejected, accepted, kernel_dropped, sent, received))
    if os.environ.get("WALKREACH_VCAN_EMULATED") == "1":
        # qemu-user may not pass the kernel's drop count (SO_RXQ_OVFL) through: reported only
        print("emulated controller: %s: %s" % ("holds" if rejected + accepted + kernel_dropped >= sent else "not shown",
                                               accounting))
    else:
        check(rejected + accepted + kernel_dropped >= sent, accounting)
else:
    check(False, "the controller's node-bus summary line with the kernel queue drops")
# At most one REJECT frame per tick: the flood does not turn into a reply flood.
if len(rejects) > 1:
    span = rejects[-1]["t"] - rejects[0]["t"]
    check(len(rejects) <= span / 0.005 + 10, "REJECT frames at most one per tick (%d in %.1f s)" % (len(rejects), span))
check(all(s["state"] in (1, 2) for s in status), "never stopped or faulted (states %s)" % sorted({s["state"] for s in status}))
# STATUS continuity, outside the floods: at 10,000 frames/s the logging candump in UML can
# miss frames itself (3 STATUS frames once, with the controller's 0 tx dropped: the sender's
# side, checked below from its summary), so a gap inside a flood does not tell a lost frame
# from the logger's.
flood_windows = [(f["first_at"] - 0.5, f["last_at"] + 0.5) for f in (goal_flood, random_flood) if f.get("first_at")]
in_flood = lambda t: any(a <= t <= b for a, b in flood_windows)
gaps = sum(1 for a, b in zip(status, status[1:])
           if (b["counter"] - a["counter"]) % 256 != 1 and not (in_flood(a["t"]) or in_flood(b["t"])))
if os.environ.get("WALKREACH_VCAN_EMULATED") == "1":
    # behind qemu the guest's one CPU is saturated (with a virtual robot that answered each
    # SYNC at once, since reverted: docs/can.md "The virtual robot"), one STATUS counter gap came after a flood,
    # outside its window, with the controller's 0 tx dropped (2026-12-25, clean-clone CI),
    # so the logger's miss is not told from a loss; reported there, the sender judged below
    print("emulated controller: STATUS counter gaps outside the floods %d (reported, not judged)" % gaps)
else:
    check(gaps == 0, "no STATUS frame lost on the node bus outside the floods (counter gaps %d)" % gaps)
m = re.search(r"node bus: \d+ frames received, \d+ rejected, \d+ goals accepted, (\d+) tx dropped", ctrl)
check(m is not None and int(m.group(1)) == 0, "the controller dropped no node-bus frame it sent (%s)" %
      (m.group(1) if m else "no summary"))

# Period kept (percentiles, late ticks counted), frames lost = 0, bus load.
print("tick period: median %(period_median)d us, p99 %(period_p99)d us, p99.9 %(period_p999)d us, max %(period_max).0f us, "
      "over 6 ms %(over_6ms)d of %(ticks)d; late ticks (>1 ms) %(late)d, missed deadlines %(missed)d" % nums)
# UML's one virtual CPU is a host process: on a loaded host (other builds on the 2 cores)
# it is descheduled for tens of ms. The protocol must ride through that (checked above: no
# fault, no frame lost); the strict period thresholds apply on a quiet host
# (WALKREACH_VCAN_STRICT_TIMING=1), the median always.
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
    check(nums["over_6ms"] <= 0.01 * nums["ticks"], "at most 1 % of ticks more than 1 ms late (strict)")
try:
    load = open("/proc/loadavg").read().split()[0]
except OSError:
    load = "?"
print("guest load average %s (the host's load is not visible from inside UML)" % load)
can_check.judge_frames(sim, [nums], check, os.environ.get("WALKREACH_VCAN_EMULATED") == "1")
can_check.judge_allocations([nums], check)
for (name, measured, computed), b in zip(nums["loads"], sim["buses"]):
    print("bus %s: %d drives, load measured %.1f %% (controller) / %.1f %% (drives), computed worst case %.1f %%" %
          (name, b["drives"], measured, 100 * b["measured_load"], computed))
    check(measured < 60.0 and computed < 60.0, "bus %s under 60 %%" % name)
sys.exit(1 if errors else 0)
