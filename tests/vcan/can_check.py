#!/usr/bin/env python3
"""Checks for the CAN vcan tests: reads candump -L logs, the controller's stdout and the
walkreach-virtual-robot report, and asserts what tests/vcan/can_*.sh ask for. Independent of the
firmware codecs: frames are decoded here from the byte layout in docs/can.md."""
import json
import os
import re
import struct
import sys


def frames(path, can_id=None):
    out = []
    for line in open(path, errors="replace"):
        m = re.match(r"\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)", line)
        if not m:
            continue
        fid = int(m.group(3), 16)
        data = bytes.fromhex(m.group(4)) if m.group(4) and not m.group(4).startswith("R") else b""
        if can_id is None or fid == can_id:
            out.append((float(m.group(1)), fid, data))
    return out


def status_frames(path):
    res = []
    for t, _, d in frames(path, 0x190):
        if len(d) == 8:
            state, fault, node, step, seq, flags, counter = struct.unpack("<BBBBHBB", d)
            res.append(dict(t=t, state=state, fault=fault, node=node, seq=seq, flags=flags, counter=counter))
    return res


def reject_frames(path):
    res = []
    for t, _, d in frames(path, 0x290):
        if len(d) == 8:
            reason, dlc, cid, seq, total = struct.unpack("<BBHHH", d)
            res.append(dict(t=t, reason=reason, dlc=dlc, id=cid, seq=seq, total=total))
    return res


def flood_report(path):
    """can_flood's summary: frames sent, goal sequences sent (goal mode), realtime clock of the
    first and last frame (the clock of candump's timestamps)."""
    text = open(path).read()
    m = re.search(r"can_flood: (\d+) frames .*?; sequences (?:(\d+)\.\.(\d+)|-); first frame at ([\d.]+), last at ([\d.]+)",
                  text)
    if not m:
        raise ValueError("%s: no can_flood summary line" % path)
    seq = (int(m.group(2)), int(m.group(3))) if m.group(2) else (None, None)
    return dict(frames=int(m.group(1)), first_sequence=seq[0], last_sequence=seq[1],
                first_at=float(m.group(4)), last_at=float(m.group(5)))


def controller_numbers(text):
    nums = {}
    m = re.search(r"tick period\s+\[us\]: median (\d+)\s+p99 (\d+)\s+p999 (\d+)\s+max ([\d.]+)\s+over 6 ms (\d+) of (\d+)", text)
    if m:
        nums.update(period_median=int(m.group(1)), period_p99=int(m.group(2)), period_p999=int(m.group(3)),
                    period_max=float(m.group(4)), over_6ms=int(m.group(5)), ticks=int(m.group(6)))
    m = re.search(r"late ticks \(>1 ms\) (\d+), missed deadlines (\d+)", text)
    if m:
        nums.update(late=int(m.group(1)), missed=int(m.group(2)))
    m = re.search(r"sync (\d+), rpdo sent (\d+) \(send dropped (\d+)\), tpdo received (\d+)", text)
    if m:
        nums.update(sync=int(m.group(1)), rpdo_sent=int(m.group(2)), rpdo_send_dropped=int(m.group(3)),
                    tpdo_received=int(m.group(4)))
    m = re.search(r"heap allocations in the tick loop: (\d+|not counted)", text)
    # None: no such line (a failure); "not counted": a sanitizer build, which interposes malloc itself
    nums["allocations"] = None if not m else m.group(1) if m.group(1) == "not counted" else int(m.group(1))
    nums["drained"] = re.search(r"shutdown: every drive heard reported NMT stopped", text) is not None
    nums["loads"] = [(b, float(meas), float(comp)) for b, meas, comp in
                     re.findall(r"bus (\S+): .*measured load ([\d.]+) %, worst-case computed ([\d.]+) %", text)]
    return nums


def judge_frames(sim, runs, check, emulated):
    """Frame accounting between walkreach-virtual-robot (sim.json) and one or more controller runs
    (controller_numbers of each), docs/can.md "Frame accounting". Both ends count a PDO
    when the kernel took it and apart when its queue was full. A frame lost between the
    two ends is a failure always. A frame the sender's kernel had no room for is judged
    only natively: under an emulator on a loaded host the kernel's soft interrupts run
    late and the send queues fill; those drops are printed."""
    tpdo_received = sum(r["tpdo_received"] for r in runs)
    rpdo_sent = sum(r["rpdo_sent"] for r in runs)
    rpdo_dropped = sum(r["rpdo_send_dropped"] for r in runs)
    print("frames: TPDO sent %d (send dropped %d) received %d; RPDO sent %d (send dropped %d) received %d" %
          (sim["tpdo_sent"], sim["tpdo_send_dropped"], tpdo_received, rpdo_sent, rpdo_dropped, sim["rpdo_received"]))
    for b in sim["buses"]:
        print("drives bus %(name)s: rx %(rx_frames)d tx %(tx_frames)d frames, tx dropped %(tx_dropped)d, "
              "rx overflow %(rx_overflow)d" % b)
    check(all(r["drained"] for r in runs), "every controller run drained until each drive reported NMT stopped")
    check(sim["tpdo_sent"] == tpdo_received and rpdo_sent == sim["rpdo_received"],
          "frames lost between sender and receiver: TPDO %d, RPDO %d" %
          (sim["tpdo_sent"] - tpdo_received, rpdo_sent - sim["rpdo_received"]))
    if emulated:
        print("emulated controller: send drops reported, not judged (TPDO %d, RPDO %d)" %
              (sim["tpdo_send_dropped"], rpdo_dropped))
    else:
        check(sim["tpdo_send_dropped"] == 0 and rpdo_dropped == 0,
              "no frame refused by a full send queue: TPDO %d, RPDO %d" % (sim["tpdo_send_dropped"], rpdo_dropped))
    check(all(b["rx_overflow"] == 0 for b in sim["buses"]), "no kernel receive overflow in the virtual drives")


def judge_allocations(runs, check):
    """No heap allocation in the controller's tick loop, in any run (the controller counts
    malloc and operator new while the loop runs: hal/linux heap_counter)."""
    counted = [r["allocations"] for r in runs]
    if all(a == "not counted" for a in counted):
        print("heap allocations in the tick loop: not counted (sanitizer build)")
        return
    check(all(a == 0 for a in counted), "no heap allocation in the controller's tick loop (%s)" %
          ", ".join("no summary line" if a is None else str(a) for a in counted))


if __name__ == "__main__":
    print(json.dumps(controller_numbers(open(sys.argv[1]).read()), indent=1))


def hold_errors(sim, posture, seeds, margin=0.003):
    """Physics-aware hold check on the virtual robot's report. A position servo of stiffness
    kp under a static load tau sits |tau|/kp from its target; each time a hold is seeded from
    the measured position (the virtual robot's power-on, the controller's start, a stop, a
    resume) the target takes that deflection on, so after `seeds` seeds a joint commanded to
    `posture` may sit up to (1 + seeds) |tau| / kp from it, plus `margin` for the load
    changing between seeds. The servo model has no load (kp null): margin only.
    Returns [(joint, |q - posture|, bound)] for every joint of `posture`."""
    out = []
    for j in sim["joints"]:
        if j["name"] not in posture:
            continue
        deflection = abs(j["tau"]) / j["kp"] if j.get("kp") else 0.0
        out.append((j["name"], abs(j["q"] - posture[j["name"]]), (1 + seeds) * deflection + margin))
    return out


def check_held(check, what, sim, posture, seeds, margin=0.003):
    """check(cond, text) on hold_errors: every joint within its bound; names the worst."""
    errors = hold_errors(sim, posture, seeds, margin)
    worst = max(errors, key=lambda e: e[1] / e[2]) if errors else ("none", 0.0, 1.0)
    largest = max(errors, key=lambda e: e[1]) if errors else ("none", 0.0, 1.0)
    check(len(errors) == len(posture) and all(e <= b for _, e, b in errors),
          "%s (%d joints; closest to its bound %s: %.1f of %.1f mrad = %d x |tau|/kp + %.0f mrad; largest error %s "
          "%.1f mrad)" % (what, len(errors), worst[0], 1e3 * worst[1], 1e3 * worst[2], 1 + seeds, 1e3 * margin,
                          largest[0], 1e3 * largest[1]))


def half_sitting(root):
    """Half-sitting from the firmware's robot file (firmware/model/hrp2_robot.hpp): the joint
    names and angles in joint order."""
    text = open(os.path.join(root, "firmware/model/hrp2_robot.hpp")).read()
    body = re.sub(r"//[^\n]*", "", re.search(r"kHrp2HalfSitting\[kHrp2JointCount\] = \{(.*?)\};", text, re.S).group(1))
    angles = [float(v) for v in body.replace("\n", " ").split(",") if v.strip()]
    names = re.sub(r"//[^\n]*", "", re.search(r"kHrp2JointNames\[kHrp2JointCount\] = \{(.*?)\};", text, re.S).group(1))
    return re.findall(r'"(\w+)"', names), angles


def reach_ready_targets(root):
    """reach_ready from the firmware's own tables: half-sitting (firmware/model/hrp2_robot.hpp)
    with the overrides of the reach_ready case (firmware/app/postures.hpp). Returns
    ({joint name: rad} for all 30 joints, the indices reach_ready moves)."""
    names, target = half_sitting(root)
    case = re.search(r"case canopen::PostureId::reach_ready:(.*?)break;",
                     open(os.path.join(root, "firmware/app/postures.hpp")).read(), re.S).group(1)
    moved = {int(i): float(v) for i, v in re.findall(r"q\[(\d+)\]\s*=\s*(-?[\d.]+)", case)}
    for i, v in moved.items():
        target[i] = v
    return dict(zip(names, target)), sorted(moved)


def judge_ode_robot(sim, check):
    """The ODE robot behind the drives stood throughout and ran in lockstep with SYNC (one
    simulated 5 ms period per SYNC period, docs/can.md "The virtual robot")."""
    check(sim.get("robot") == "ode", "the virtual robot ran the ODE HRP-2")
    ode = sim.get("ode", {})
    if not ode:
        return
    check(not ode["fell"], "the simulated robot did not fall")
    # half-sitting waist height 0.6487 m (docs/sim.md)
    check(ode["min_waist_height"] > 0.60 and abs(ode["waist_height"] - 0.6487) < 0.02,
          "waist height %.4f m at the end, min %.4f m (half-sitting 0.6487 m)" % (ode["waist_height"], ode["min_waist_height"]))
    check(ode["max_trunk_tilt"] < 0.1, "trunk tilt at most %.4f rad" % ode["max_trunk_tilt"])
    syncs = max(b["syncs"] for b in sim["buses"])
    check(ode["physics_steps"] == 5 * ode["periods"] and abs(ode["periods"] - (syncs - 1)) <= 1,
          "lockstep: %d SYNC, %d periods simulated, %d physics steps, %.3f s simulated" %
          (syncs, ode["periods"], ode["physics_steps"], ode["sim_time"]))
    print("ODE compute per 5 ms period: mean %.0f us, max %d us" % (ode["period_compute_us_mean"], ode["period_compute_us_max"]))
