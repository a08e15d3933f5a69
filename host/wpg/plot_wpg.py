#!/usr/bin/env python3
"""Plot a `walkreach wpg` run: DIR/wpg.csv, DIR/footsteps.csv -> DIR/wpg.png.

Top: the ground plane (CoM and ZMP paths, sole rectangles at every landing), as tall as
the walk is wide. Below: CoM and ZMP against time, forward and lateral.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402
from plotting import plt  # noqa: E402


def main(out_dir):
    run = plotting.read_columns(f"{out_dir}/wpg.csv")
    steps = plotting.read_columns(f"{out_dir}/footsteps.csv")
    t = run["time_s"]
    soles = [(run["left_x_m"][0], run["left_y_m"][0], run["left_yaw_rad"][0], "tab:blue"),
             (run["right_x_m"][0], run["right_y_m"][0], run["right_yaw_rad"][0], "tab:red")]
    for i in range(len(steps.get("step", []))):
        soles.append((steps["x_m"][i], steps["y_m"][i], steps["yaw_rad"][i],
                      "tab:blue" if steps["foot"][i] == "left" else "tab:red"))
    outlines = [(plotting.sole_outline(x, y, yaw), colour) for x, y, yaw, colour in soles]
    xs = [v for (ox, _), _ in outlines for v in ox] + list(run["com_x_m"]) + list(run["zmp_x_m"])
    ys = [v for (_, oy), _ in outlines for v in oy] + list(run["com_y_m"]) + list(run["zmp_y_m"])
    width = 10.0
    top = plotting.top_view_height(xs, ys, width)
    fig, (ax0, ax1, ax2) = plt.subplots(3, 1, figsize=(width, top + 6.0),
                                        gridspec_kw={"height_ratios": [top, 3.0, 3.0]})
    for (ox, oy), colour in outlines:
        ax0.plot(ox, oy, color=colour, lw=1)
    ax0.plot(run["com_x_m"], run["com_y_m"], "k-", lw=1.5, label="CoM")
    ax0.plot(run["zmp_x_m"], run["zmp_y_m"], "g-", lw=1, label="ZMP (reference)")
    ax0.set_aspect("equal", adjustable="datalim")
    ax0.set_xlabel("x [m]")
    ax0.set_ylabel("y [m]")
    ax0.legend(loc="best")
    ax0.set_title("walkreach WPG: footsteps (blue left, red right), CoM and ZMP")
    for ax, axis in ((ax1, "x"), (ax2, "y")):
        ax.plot(t, run[f"com_{axis}_m"], "k-", label=f"CoM {axis}")
        ax.plot(t, run[f"zmp_{axis}_m"], "g-", label=f"ZMP {axis}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{axis} [m]")
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
    plotting.save(fig, f"{out_dir}/wpg.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
