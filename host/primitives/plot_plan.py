#!/usr/bin/env python3
"""Plots of `walkreach plan --out DIR`: joint trajectories, pelvis references, footsteps."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402
from plotting import plt  # noqa: E402

d = sys.argv[1]
run = plotting.read_columns(f"{d}/trajectory.csv")
plan = plotting.read_json(f"{d}/plan.json")
t = run["time_s"]
joints = [k for k in run if k.endswith(tuple("0123456789"))]
fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
for k in joints:
    axes[0].plot(t, run[k], lw=0.8, label=k)
axes[0].set_ylabel("joint angle [rad]")
axes[0].legend(fontsize=5, ncol=6)
axes[1].plot(t, run["v_ref_mps"], label="v_ref [m/s]")
axes[1].plot(t, run["omega_ref_radps"], label="omega_ref [rad/s]")
axes[1].legend(fontsize=7)
axes[2].plot(t, run["pelvis_x_m"], "k", label="pelvis x [m]")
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
plotting.save(fig, f"{d}/plan.png")
