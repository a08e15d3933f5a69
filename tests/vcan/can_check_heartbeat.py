#!/usr/bin/env python3
"""Verdict of tests/vcan/can_heartbeat.sh (see there).

    can_check_heartbeat.py WORK TIMEOUT_MS

Each fault case must report the injected node's fault and no other: the controller's first
(and only) stop names that fault and node, and so does the first STATUS frame in state
stopped, with no STATUS frame before it carrying a fault. The drive-bus log is the
independent record that the injected fault happened before that stop."""
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work, timeout_ms, root = sys.argv[1], int(sys.argv[2]), sys.argv[3]
errors = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)


STOPPED = 3
FAULTS = {1: "heartbeat_lost", 2: "drive_fault"}
half_sitting = dict(zip(*can_check.half_sitting(root)))  # every joint but the faulted one (see held)


def resume_times(name):
    """Guest clock when the script saw the stop and when it sent the resume (marks file)."""
    marks = open(os.path.join(work, name + ".ctrl.marks")).read()
    seen = re.search(r"stop seen ([\d.]+)", marks)
    sent = re.search(r"resume sent ([\d.]+)", marks)
    return (float(seen.group(1)) if seen else None), (float(sent.group(1)) if sent else None)


def load(name):
    ctrl = open(os.path.join(work, name + ".ctrl.out")).read()
    sim = json.load(open(os.path.join(work, name + ".sim.json")))
    status = can_check.status_frames(os.path.join(work, name + ".node.log"))
    drives = can_check.frames(os.path.join(work, name + ".drives.log"))
    return ctrl, sim, status, drives


# Holds seeded from the measured posture before the end of each case (can_check.hold_errors):
# the virtual robot's power-on hold and the controller's start hold in every case, then the
# stop (the drives leave operation enabled and brake where they are) and, in the EMCY case,
# the resume (the controller holds the measured posture again).
HOLD_SEEDS = {"silent": 3, "emcy": 4, "stall": 2}


FAULTED_JOINT = {"silent": "CHEST_JOINT0", "emcy": "RARM_JOINT3"}  # nodes 13 and 20


def held(name, sim):
    others = {k: v for k, v in half_sitting.items() if k != FAULTED_JOINT.get(name)}
    can_check.check_held(check, "%s: the other joints held half-sitting" % name, sim, others, HOLD_SEEDS[name])


def figures(name, ctrl, sim):
    nums = can_check.controller_numbers(ctrl)
    can_check.judge_allocations([nums], lambda ok, what: check(ok, "%s: %s" % (name, what)))
    print("%s: tick period median %d us, p99 %d us, max %.0f us; late ticks %d, missed deadlines %d; drives: longest "
          "heartbeat interval %.0f ms (node %d), longest loop gap %.0f ms" %
          (name, nums["period_median"], nums["period_p99"], nums["period_max"], nums["late"], nums["missed"],
           sim["max_heartbeat_interval_us"] / 1000, sim["max_heartbeat_interval_node"], sim["max_loop_gap_us"] / 1000))


for name, fault, node in (("silent", 1, 13), ("emcy", 2, 20)):
    ctrl, sim, status, drives = load(name)
    what = "%s: %s of node %d" % (name, FAULTS[fault], node)
    stops = re.findall(r"controlled stop at tick (\d+): (\w+), node (\d+)", ctrl)
    check(len(stops) >= 1 and stops[0][1:] == (FAULTS[fault], str(node)),
          "%s is the controller's first stop (stops: %s)" % (what, ["%s node %s at tick %s" % (s[1], s[2], s[0])
                                                                   for s in stops] or "none"))
    stopped = [s for s in status if s["state"] == STOPPED]
    first = stopped[0] if stopped else None
    check(first is not None and (first["fault"], first["node"]) == (fault, node),
          "%s in the first STATUS stopped (%s)" % (what, "fault %d node %d" % (first["fault"], first["node"])
                                                   if first else "none"))
    before = [s for s in status if first is not None and s["t"] < first["t"] and s["fault"] != 0]
    check(first is not None and not before, "%s: no fault reported before it (%s)" %
          (name, sorted({(s["fault"], s["node"]) for s in before})))
    if first is not None:
        if name == "silent":  # node 13's heartbeats (0x70D on vcan0) ended before the stop
            hb = [t for t, fid, _ in drives if fid == 0x700 + node]
            check(len(hb) > 0 and hb[-1] < first["t"],
                  "silent: node 13's last heartbeat on vcan0 precedes the stop (%d heartbeats)" % len(hb))
            resumed = any(s["state"] in (1, 2) and s["t"] > first["t"] and s["fault"] == 0 for s in status)
            check(not resumed and status[-1]["state"] == STOPPED, "silent: resume refused while the drive is silent")
            # ... and refused for the right reason: the controller received the resume and
            # answered it (a REJECT), instead of never seeing it
            nb = re.search(r"node bus: (\d+) frames received, (\d+) rejected", ctrl)
            check(nb is not None and int(nb.group(1)) >= 1 and int(nb.group(2)) >= 1,
                  "silent: the controller received the resume and refused it (%s)" %
                  (nb.group(0) if nb else "no summary"))
        else:  # node 20's EMCY (0x094 on vcan2, non-zero error code) came before the stop
            emcy = [t for t, fid, d in drives if fid == 0x80 + node and len(d) == 8 and d[0:2] != b"\0\0"]
            check(len(emcy) > 0 and emcy[0] < first["t"], "emcy: node 20's EMCY on vcan2 precedes the stop")
            resumed = [s for s in status if s["state"] in (1, 2) and s["t"] > first["t"] and s["fault"] == 0]
            check(len(resumed) > 0, "emcy: resume resets the drive fault and clears the stop")
    seen, sent = resume_times(name)
    last = status[-1]["t"] if status else None
    print("%s: stop in STATUS at %s, seen by the script %s, resume sent %s, last STATUS %s (s after the stop)" %
          (name, "%.3f" % first["t"] if first else "-", *("%+.2f" % (x - first["t"]) if x and first else "-"
                                                           for x in (seen, sent, last))))
    check(sent is not None and last is not None and sent < last - 1.0,
          "%s: the resume went out while the controller ran (more than 1 s before its last STATUS)" % name)
    held(name, sim)
    figures(name, ctrl, sim)

# A stalled controller: the drives' heartbeats waited in the socket queue, so no drive is lost.
ctrl, sim, status, drives = load("stall")
stops = re.findall(r"controlled stop at tick (\d+): (\w+), node (\d+)", ctrl)
check(not stops, "stall: no stop after the controller was stopped for %d ms, twice the %d ms heartbeat consumer "
      "time (stops: %s)" % (2 * timeout_ms, timeout_ms, ["%s node %s" % s[1:] for s in stops]))
check(len(status) > 0 and all(s["state"] != STOPPED and s["fault"] == 0 for s in status),
      "stall: every STATUS frame without a fault (%s)" % sorted({(s["state"], s["fault"], s["node"]) for s in status}))
check(re.search(r"state standing after 2400 ticks", ctrl) is not None,  # --seconds 12: 2400 ticks of 5 ms
      "stall: the controller ran all its ticks after SIGCONT, standing")
# The stop shows as the longest gap between STATUS frames (10 Hz); node 1's heartbeats on
# vcan0 (0x701) inside it are the frames that waited in the controller's queue.
status_t = [s["t"] for s in status]
gaps = [(b - a, a, b) for a, b in zip(status_t, status_t[1:])]
gap, gap_from, gap_to = max(gaps) if gaps else (0.0, 0.0, 0.0)
queued = [t for t, fid, _ in drives if fid == 0x701 and gap_from < t < gap_to]
check(gap * 1000 >= 2 * timeout_ms and len(queued) > 0,
      "stall: the controller was silent for %.0f ms and node 1 sent %d heartbeats meanwhile" % (gap * 1000, len(queued)))
held("stall", sim)
figures("stall", ctrl, sim)
sys.exit(1 if errors else 0)
