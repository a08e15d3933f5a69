#!/usr/bin/env python3
"""Checks for the CAN vcan tests: reads candump -L logs, the controller's stdout and the
walkreach-sim report, and asserts what tests/vcan/can_*.sh ask for. Independent of the
firmware codecs: frames are decoded here from the byte layout in docs/can.md."""
import json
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
    m = re.search(r"sync (\d+), rpdo sent (\d+), tpdo received (\d+)", text)
    if m:
        nums.update(sync=int(m.group(1)), rpdo_sent=int(m.group(2)), tpdo_received=int(m.group(3)))
    nums["loads"] = [(b, float(meas), float(comp)) for b, meas, comp in
                     re.findall(r"bus (\S+): .*measured load ([\d.]+) %, worst-case computed ([\d.]+) %", text)]
    return nums


if __name__ == "__main__":
    print(json.dumps(controller_numbers(open(sys.argv[1]).read()), indent=1))
