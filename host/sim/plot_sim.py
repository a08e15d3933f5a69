#!/usr/bin/env python3
"""Plots of a `walkreach sim` run (docs/sim.md "Log format").

usage: plot_sim.py DIR     reads DIR/log.csv and DIR/frames.csv, writes
  DIR/zmp.png           reference, measured (ankle F/T) and multibody ZMP, CoM projection; x and y
  DIR/com.png           CoM position and waist height
  DIR/torques.png       leg and chest joint torques, ankle pitch against the 30 N m line (paper Fig. 15)
  DIR/foot_forces.png   normal ground reaction per foot, their sum against m g, the 800 N line (Fig. 16)
  DIR/stick.png         stick figure (side and front views) at several instants
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_log(path):
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = np.array([[float(x) for x in r] for r in reader if r])
    if rows.size == 0:
        rows = np.zeros((0, len(header)))
    return header, rows


def col(header, rows, name):
    return rows[:, header.index(name)]


def read_frames(path):
    with open(path) as f:
        names = f.readline().strip().split(",")[1:]
        parents = [int(x) for x in f.readline().strip().split(",")[1:]]
        f.readline()
        data = np.array([[float(x) for x in line.split(",")] for line in f if line.strip()])
    return names, parents, data


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    header, rows = read_log(os.path.join(out, "log.csv"))
    if rows.shape[0] == 0:
        print("plot_sim.py: empty log", file=sys.stderr)
        return 1
    t = col(header, rows, "t")

    # ZMP
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, a in zip(axes, "xy"):
        ax.plot(t, 1e3 * col(header, rows, "zmp_ref." + a), "k--", lw=1, label="reference (CoM projection)")
        ax.plot(t, 1e3 * col(header, rows, "zmp." + a), lw=1, label="measured (ankle F/T)")
        ax.plot(t, 1e3 * col(header, rows, "zmp_mb." + a), lw=1, alpha=0.8, label="multibody (kinematics)")
        ax.set_ylabel(f"ZMP {a} [mm]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[1].set_xlabel("t [s]")
    fig.suptitle("ZMP, world frame")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "zmp.png"), dpi=100)
    plt.close(fig)

    # CoM
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    axes[0].plot(t, 1e3 * col(header, rows, "com.x"), label="CoM x")
    axes[0].plot(t, 1e3 * col(header, rows, "com.y"), label="CoM y")
    axes[0].set_ylabel("[mm]")
    axes[0].legend(fontsize=8)
    axes[0].grid(alpha=0.3)
    axes[1].plot(t, col(header, rows, "com.z"), label="CoM z")
    axes[1].plot(t, col(header, rows, "waist_z"), label="waist (BODY) z")
    axes[1].set_ylabel("[m]")
    axes[1].set_xlabel("t [s]")
    axes[1].legend(fontsize=8)
    axes[1].grid(alpha=0.3)
    fig.suptitle("Centre of mass, world frame")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "com.png"), dpi=100)
    plt.close(fig)

    # torques
    tau_cols = [h for h in header if h.startswith("tau.")]
    legs = [h for h in tau_cols if "LEG" in h or "CHEST" in h]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for h in legs:
        axes[0].plot(t, col(header, rows, h), lw=0.8, label=h[4:])
    axes[0].set_ylabel("joint torque [N m]")
    axes[0].legend(fontsize=6, ncol=4)
    axes[0].grid(alpha=0.3)
    for h in ("tau.RLEG_JOINT4", "tau.LLEG_JOINT4"):
        if h in header:
            axes[1].plot(t, col(header, rows, h), label=h[4:] + " (ankle pitch)")
    axes[1].axhline(30, color="r", ls="--", lw=1, label="30 N m (paper Fig. 15)")
    axes[1].axhline(-30, color="r", ls="--", lw=1)
    axes[1].set_ylabel("[N m]")
    axes[1].set_xlabel("t [s]")
    axes[1].legend(fontsize=8)
    axes[1].grid(alpha=0.3)
    fig.suptitle("Servo torques (legs, chest)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "torques.png"), dpi=100)
    plt.close(fig)

    # foot forces
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(t, col(header, rows, "grf_r.fz"), label="right foot")
    ax.plot(t, col(header, rows, "grf_l.fz"), label="left foot")
    ax.plot(t, col(header, rows, "fz_sum"), "k", lw=1, label="sum")
    ax.plot(t, col(header, rows, "ft_r.fz"), ":", lw=1, label="right ankle F/T fz")
    ax.plot(t, col(header, rows, "ft_l.fz"), ":", lw=1, label="left ankle F/T fz")
    ax.axhline(800, color="r", ls="--", lw=1, label="800 N (paper Fig. 16)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("normal force [N]")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    fig.suptitle("Ground reaction forces")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "foot_forces.png"), dpi=100)
    plt.close(fig)

    # stick figure strip
    names, parents, frames = read_frames(os.path.join(out, "frames.csv"))
    if frames.shape[0] > 0:
        n_shots = min(8, frames.shape[0])
        picks = np.linspace(0, frames.shape[0] - 1, n_shots).astype(int)
        fig, axes = plt.subplots(2, n_shots, figsize=(2.2 * n_shots, 6.5), squeeze=False)
        for c, idx in enumerate(picks):
            row = frames[idx]
            pts = row[1:].reshape(-1, 3)
            for r, (a, label) in enumerate(((0, "x"), (1, "y"))):
                ax = axes[r][c]
                for i, p in enumerate(parents):
                    if p >= 0:
                        ax.plot([pts[p, a], pts[i, a]], [pts[p, 2], pts[i, 2]], "b-", lw=1.5)
                ax.plot(pts[:, a], pts[:, 2], "k.", ms=3)
                ax.axhline(0, color="0.5", lw=1)
                centre = pts[0, a]
                ax.set_xlim(centre - 0.5, centre + 0.5)
                ax.set_ylim(-0.05, 1.6)
                ax.set_aspect("equal")
                ax.tick_params(labelsize=6)
                ax.set_title(f"t={row[0]:.1f} s, {'side' if r == 0 else 'front'}", fontsize=7)
                ax.set_xlabel(f"{label} [m]", fontsize=7)
        fig.suptitle("Stick figure: side view (x-z) and front view (y-z)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "stick.png"), dpi=100)
        plt.close(fig)
    print("plots written to", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
