#!/usr/bin/env python3
"""Verdict of tests/vcan/can_flash.sh: the table active after the restart is v2 (CRC-32
trailer of the file, read here), the refusals were reported, the robot kept standing."""
import json
import os
import re
import struct
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can_check  # noqa: E402

work = sys.argv[1]
run1 = open(os.path.join(work, "ctrl1.out")).read()
run2 = open(os.path.join(work, "ctrl2.out")).read()
errors = []

def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        errors.append(what)

v2 = open(os.path.join(work, "v2.tbl"), "rb").read()
(v2_crc,) = struct.unpack("<I", v2[-4:])
check("active primitive table: none" in run1, "first start: no table")
check(re.search(r"primitive table activated: slot A, generation 1", run1) is not None, "v1 activated in slot A")
check(re.search(r"primitive table activated: slot B, generation 2, crc32 %08x" % v2_crc, run1) is not None, "v2 activated in slot B")
for reason in ("transfer_aborted", "table_invalid (crc_mismatch)", "signature_invalid", "model_mismatch"):
    check("primitive flash refused: " + reason in run1, "refusal reported: " + reason)
check("model flash refused: content_refused" in run1 and "model table refused by the model loader" in run1,
      "the unloadable model table refused by the model loader, before its swap")
check("active model table: none" in run2, "after restart: no model table (none was activated)")
check(("active primitive table: slot B, generation 2, crc32 %08x, %d bytes" % (v2_crc, len(v2))) in run2,
      "after restart: v2 active from slot B")
status = can_check.status_frames(os.path.join(work, "node.log"))
check(status and all(s["state"] in (1, 2) for s in status), "robot kept standing while flashing")
check(any(s["flags"] & 0x08 for s in status), "STATUS showed the flash in progress")
nums = can_check.controller_numbers(run1)
print("tick period while flashing: median %(period_median)d us, p99 %(period_p99)d us, max %(period_max).0f us, "
      "late ticks %(late)d, missed deadlines %(missed)d" % nums)
m = re.search(r"tick compute \[us\]: median (\d+)\s+p99 (\d+)\s+max ([\d.]+)", run1)
if m:
    print("tick compute while flashing: median %s us, p99 %s us, max %s us" % m.groups())
# Under an emulator (the aarch64 build under qemu, inside UML, on a loaded host) the
# controller's tick itself can take longer than 5 ms: the period is reported, the
# functional result judged (WALKREACH_VCAN_EMULATED, set by the test script).
if os.environ.get("WALKREACH_VCAN_EMULATED") == "1":
    print("emulated controller: median period %d us reported, not judged" % nums["period_median"])
else:
    check(4500 <= nums["period_median"] <= 5500, "median period 5 ms +- 0.5 ms while flashing")
for line in run1.splitlines():
    if line.startswith("primitive table activated"):
        print("measured: " + line)
sim = json.load(open(os.path.join(work, "sim.json")))
nums2 = can_check.controller_numbers(run2)
for line in (run1 + run2).splitlines():
    if line.startswith("bus "):
        print("controller " + line)
can_check.judge_frames(sim, [nums, nums2], check, os.environ.get("WALKREACH_VCAN_EMULATED") == "1")
can_check.judge_allocations([nums, nums2], check)
sys.exit(1 if errors else 0)
