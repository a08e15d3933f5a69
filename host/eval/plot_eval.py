#!/usr/bin/env python3
"""Figures of a `walkreach eval` directory (docs/eval.md "Figures").

usage: plot_eval.py DIR     reads DIR/results.json (and, for Fig. 11, the first goal's
run logs DIR/runs/g00_ours*/log.csv), writes
  DIR/table1.png            falls per speed third and mode, the paper's beside ours (Table 1)
  DIR/fig4_q.png            Q against the number of sources, anechoic and PCA (Fig. 4)
  DIR/fig9_errors.png       planned against executed step lengths and reach (Fig. 9)
  DIR/fig11_zmp_x.png       ZMP x on the first goal: reference, no filter, DF legs, DF full (Fig. 11)
  DIR/fig13_steps.png       executed step lengths against the goal distance (Fig. 13)
  DIR/fig14_zmp_lateral.png lateral ZMP std per stance interval, per mode, the 2 mm line (Fig. 14)
  DIR/fig15_ankle.png       ankle pitch torque peaks while walking, the 30 N m line (Fig. 15)
  DIR/fig16_grf.png         GRF peaks while walking, the 800 N line (Fig. 16)
Every value drawn comes from results.json or a run's log; nothing is computed here that the
report does not state.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402
from plotting import np, plt  # noqa: E402

MODES = ["ours", "ours_demo", "naive_3+2", "naive_4+3", "naive_5+4"]
THIRDS = ["slow", "middle", "fast"]


def table1(d, r):
    fig, ax = plt.subplots(figsize=(8, 3.6))
    w = 0.16
    for k, mode in enumerate(MODES):
        t = r["table1"][mode]
        x = np.arange(3) + (k - 2) * w
        runs = [max(1, n) for n in t["runs"]]
        ax.bar(x, [f / n for f, n in zip(t["falls"], runs)], w, label=mode + " (walkreach)")
        if t["paper_falls_of_10"] is not None:
            ax.plot(x, [f / 10.0 for f in t["paper_falls_of_10"]], "k_", ms=14, mew=2)
    ax.plot([], [], "k_", ms=14, mew=2, label="paper")
    ax.set_xticks(range(3), THIRDS)
    ax.set_ylabel("fraction of goals that fell")
    ax.set_ylim(0, 1.05)
    ax.set_title("Table 1: falls per speed third")
    ax.legend(fontsize=7, ncol=3)
    plotting.save(fig, os.path.join(d, "table1.png"))


def fig4(d, r):
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.2), sharey=True)
    for a, ax in enumerate(axes):
        comps = [q["components"][a] for q in r["fig4"]]
        ax.plot(comps, [q["Q_anechoic"][a] for q in r["fig4"]], "o-", label="anechoic")
        ax.plot(comps, [q["Q_pca"][a] for q in r["fig4"]], "s--", label="PCA")
        for q, c in zip(r["fig4"], comps):
            ax.annotate(q["sources"], (c, q["Q_anechoic"][a]), fontsize=7)
        ax.set_title("action %d" % (a + 1))
        ax.set_xlabel("components")
    axes[0].set_ylabel("Q")
    axes[0].legend(fontsize=8)
    plotting.save(fig, os.path.join(d, "fig4_q.png"))


def fig9(d, r):
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for ax, key, title in zip(axes, ["step_error_mm", "reach_error_mm"], ["step length", "reach"]):
        v = r["fig9"][key]["values"]
        if v:
            ax.hist(v, bins=20)
        ax.axvline(5, color="k", ls="--", lw=1, label="5 mm (goal)")
        ax.axvline(10, color="r", ls=":", lw=1, label="10 mm (paper)")
        ax.set_xlabel("|executed - planned| [mm]")
        ax.set_title("Fig. 9: " + title + " (%d)" % len(v))
        ax.legend(fontsize=7)
    plotting.save(fig, os.path.join(d, "fig9_errors.png"))


def fig11(d, r):
    fig, ax = plt.subplots(figsize=(10, 3.6))
    drew_ref = False
    for rid, label in [("g00_ours_filter_off", "measured, no filter"), ("g00_ours", "measured, DF legs"),
                       ("g00_ours_filter_full", "measured, DF full")]:
        path = os.path.join(d, "runs", rid, "log.csv")
        if not os.path.exists(path):
            continue
        c = plotting.read_columns(path)
        walking = np.asarray(c["state"]) == 1
        t = np.asarray(c["t"])
        if not drew_ref:
            ax.plot(t[walking], np.asarray(c["zmp_ref.x"])[walking], "k", lw=1.5, label="reference (WPG)")
            drew_ref = True
        ax.plot(t[walking], np.asarray(c["zmp.x"])[walking], lw=0.8, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ZMP x [m]")
    ax.set_title("Fig. 11: ZMP x while walking, first goal")
    ax.legend(fontsize=7)
    plotting.save(fig, os.path.join(d, "fig11_zmp_x.png"))


def fig13(d, r):
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for p in r["fig13"]:
        s = p["steps_m"] or []
        ax.plot([p["distance_m"]] * len(s), s, "b.", ms=4)
        ps = p["planned_steps_m"] or []
        ax.plot([p["distance_m"]] * len(ps), ps, "r_", ms=6)
    ax.plot([], [], "b.", label="executed (heel strikes)")
    ax.plot([], [], "r_", label="planned")
    ax.set_xlabel("goal distance [m]")
    ax.set_ylabel("step [m]")
    ax.set_title("Fig. 13: step sizes against goal distance (ours)")
    ax.legend(fontsize=8)
    plotting.save(fig, os.path.join(d, "fig13_steps.png"))


def per_mode(d, r, key, field, line, ylabel, title, name):
    fig, ax = plt.subplots(figsize=(7, 3.4))
    groups = [m for m in MODES + ["training"] if m in r[key]]
    for k, m in enumerate(groups):
        v = r[key][m].get(field) or []
        ax.plot(np.full(len(v), k) + np.random.RandomState(k).uniform(-0.15, 0.15, len(v)), v, ".", ms=4)
    ax.axhline(line, color="r", ls="--", lw=1)
    ax.set_xticks(range(len(groups)), groups)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    plotting.save(fig, os.path.join(d, name))


def main(d):
    r = plotting.read_json(os.path.join(d, "results.json"))
    table1(d, r)
    fig4(d, r)
    fig9(d, r)
    fig11(d, r)
    fig13(d, r)
    per_mode(d, r, "fig14", "values", 2.0, "lateral ZMP std [mm]", "Fig. 14: per stance interval", "fig14_zmp_lateral.png")
    per_mode(d, r, "fig15", "per_run", 30.0, "peak [N m]", "Fig. 15: ankle pitch torque while walking", "fig15_ankle.png")
    per_mode(d, r, "fig16", "per_run", 800.0, "peak [N]", "Fig. 16: GRF on one foot while walking", "fig16_grf.png")


if __name__ == "__main__":
    main(sys.argv[1])
