#!/usr/bin/env python3
"""Plot a `walkreach wpg` run: DIR/wpg.csv, DIR/footsteps.csv -> DIR/wpg.png.

Top: the ground plane (CoM and ZMP paths, sole rectangles at every landing).
Bottom: CoM and ZMP against time, forward and lateral.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FOOT_LENGTH, FOOT_WIDTH = 0.2172, 0.1380  # [m] HRP-2 sole (docs/model.md "Sources")


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def sole(x, y, yaw):
    hx, hy = FOOT_LENGTH / 2, FOOT_WIDTH / 2
    pts = [(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy), (hx, hy)]
    c, s = math.cos(yaw), math.sin(yaw)
    return [x + c * a - s * b for a, b in pts], [y + s * a + c * b for a, b in pts]


def main(out_dir):
    rows = read(f"{out_dir}/wpg.csv")
    steps = read(f"{out_dir}/footsteps.csv")
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    t = col("time_s")
    fig, (ax0, ax1, ax2) = plt.subplots(3, 1, figsize=(10, 12), gridspec_kw={"height_ratios": [2, 1, 1]})
    first = rows[0]
    for x, y, yaw, colour in ((float(first["left_x_m"]), float(first["left_y_m"]), float(first["left_yaw_rad"]), "tab:blue"),
                              (float(first["right_x_m"]), float(first["right_y_m"]), float(first["right_yaw_rad"]), "tab:red")):
        ax0.plot(*sole(x, y, yaw), color=colour, lw=1)
    for s in steps:
        colour = "tab:blue" if s["foot"] == "left" else "tab:red"
        ax0.plot(*sole(float(s["x_m"]), float(s["y_m"]), float(s["yaw_rad"])), color=colour, lw=1)
    ax0.plot(col("com_x_m"), col("com_y_m"), "k-", lw=1.5, label="CoM")
    ax0.plot(col("zmp_x_m"), col("zmp_y_m"), "g-", lw=1, label="ZMP (reference)")
    ax0.set_aspect("equal")
    ax0.set_xlabel("x [m]")
    ax0.set_ylabel("y [m]")
    ax0.legend(loc="best")
    ax0.set_title("walkreach WPG: footsteps (blue left, red right), CoM and ZMP")
    for ax, axis in ((ax1, "x"), (ax2, "y")):
        ax.plot(t, col(f"com_{axis}_m"), "k-", label=f"CoM {axis}")
        ax.plot(t, col(f"zmp_{axis}_m"), "g-", label=f"ZMP {axis}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{axis} [m]")
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{out_dir}/wpg.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
