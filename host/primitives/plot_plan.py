#!/usr/bin/env python3
"""Plots of `walkreach plan --out DIR`: joint trajectories, pelvis references, footsteps."""
import csv
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/trajectory.csv")))
plan = json.load(open(f"{d}/plan.json"))
t = [float(r["time_s"]) for r in rows]
joints = [k for k in rows[0].keys() if k.endswith(tuple("0123456789"))]
fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
for k in joints:
    axes[0].plot(t, [float(r[k]) for r in rows], lw=0.8, label=k)
axes[0].set_ylabel("joint angle [rad]")
axes[0].legend(fontsize=5, ncol=6)
axes[1].plot(t, [float(r["v_ref_mps"]) for r in rows], label="v_ref [m/s]")
axes[1].plot(t, [float(r["omega_ref_radps"]) for r in rows], label="omega_ref [rad/s]")
axes[1].legend(fontsize=7)
axes[2].plot(t, [float(r["pelvis_x_m"]) for r in rows], "k", label="pelvis x [m]")
for f in plan["plan"]["footsteps"]:
    axes[2].plot(f["t_s"], f["x_m"], "o", color="r" if f["side"] == "right" else "b")
axes[2].axhline(plan["goal"]["distance_m"], color="gray", ls="--", label="drawer (initial)")
if "jump" in plan:
    axes[2].axhline(plan["jump"]["to_m"], color="m", ls="--", label="drawer (after the jump)")
    for ax in axes:
        ax.axvline(plan["jump"]["at_s"], color="m", lw=0.6)
for a in plan["plan"]["actions"]:
    for ax in axes:
        ax.axvline(a["start_s"], color="k", lw=0.3)
axes[2].set_xlabel("time [s]")
axes[2].legend(fontsize=7)
axes[0].set_title(f"{plan['plan']['normal_steps']} normal steps, reach {plan['plan']['reach_m']:.3f} m")
fig.tight_layout()
fig.savefig(f"{d}/plan.png", dpi=100)
