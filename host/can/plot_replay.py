"""Plots of a decoded candump log (walkreach monitor --replay LOG --plots DIR, docs/can.md
"Host tools"): DIR/replay.csv -> DIR/replay.png.

Panels, against the log's time: the controller's state (STATUS) with the goals sent (GOAL)
and the frames it refused (REJECT, with the reason's name); the steps completed; the ZMP
it measured from the ankle F/T nodes (TELEMETRY, pelvis frame; not_available samples left
out); the tick period and the late-tick count it reports. Signals the log does not carry
leave their panel empty with a note.

    python3 plot_replay.py DIR
"""
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402

plt, np = plotting.plt, plotting.np


def series(cols, message, signal, measured_only=True):
    """(times, values, labels) of one signal; measured_only drops the rows whose raw value the
    DBC names as not a measurement (not_available, not_a_number)."""
    keep = [i for i in range(len(cols["time_s"])) if cols["message"][i] == message and cols["signal"][i] == signal and
            not (measured_only and cols["label"][i] in ("not_available", "not_a_number"))]
    return (np.array([cols["time_s"][i] for i in keep]), np.array([cols["value"][i] for i in keep]),
            [cols["label"][i] for i in keep])


def empty(ax, what):
    ax.text(0.5, 0.5, "no %s frames in the log" % what, transform=ax.transAxes, ha="center", va="center", color="0.4")


def main(out):
    cols = plotting.read_columns(os.path.join(out, "replay.csv"))
    if not isinstance(cols.get("label"), list):  # an all-numeric (or empty) label column
        cols["label"] = [""] * len(cols.get("time_s", []))
    for text in ("message", "signal", "bus"):
        if not isinstance(cols.get(text), list):
            cols[text] = [str(v) for v in cols.get(text, [])]
    fig, axes = plt.subplots(4, 1, figsize=(11, 10), sharex=True)

    ax = axes[0]
    t, state, names = series(cols, "STATUS", "state", measured_only=False)
    if len(t):
        ax.step(t, state, where="post", color="C0")
        ticks = sorted({(int(v), n) for v, n in zip(state, names)})
        ax.set_yticks([v for v, _ in ticks], ["%d %s" % (v, n) for v, n in ticks])
    else:
        empty(ax, "STATUS")
    tg, seq, _ = series(cols, "GOAL", "sequence", measured_only=False)
    for x, s in zip(tg, seq):
        ax.axvline(x, color="C2", lw=1, ls="--")
        ax.annotate("goal %d" % s, (x, 1.0), xycoords=("data", "axes fraction"), rotation=90, va="top", ha="right",
                    fontsize=8, color="C2")
    tr, _, reasons = series(cols, "REJECT", "reason", measured_only=False)
    for x, r in zip(tr, reasons):
        ax.axvline(x, color="C3", lw=1, ls=":")
        ax.annotate("REJECT %s" % r, (x, 0.02), xycoords=("data", "axes fraction"), rotation=90, va="bottom",
                    ha="left", fontsize=8, color="C3")
    ax.set_ylabel("state (STATUS)")
    ax.set_title("Controller over CAN, decoded with the DBC files")

    ax = axes[1]
    t, step, _ = series(cols, "STATUS", "step_index")
    if len(t):
        ax.step(t, step, where="post", color="C1")
    else:
        empty(ax, "STATUS")
    ax.set_ylabel("steps completed")

    ax = axes[2]
    tx, zx, _ = series(cols, "TELEMETRY", "zmp_x")
    ty, zy, _ = series(cols, "TELEMETRY", "zmp_y")
    if len(tx) or len(ty):
        ax.plot(tx, 1e3 * zx, ".", ms=2, label="x")
        ax.plot(ty, 1e3 * zy, ".", ms=2, label="y")
        ax.legend(loc="upper right", markerscale=4)
    else:
        empty(ax, "measured TELEMETRY ZMP")
    ax.set_ylabel("ZMP, pelvis frame [mm]")

    ax = axes[3]
    t, period, _ = series(cols, "TELEMETRY", "tick_period")
    if len(t):
        ax.plot(t, 1e-3 * period, ".", ms=2, color="C4", label="tick period")
        ax.set_ylabel("tick period [ms]")
        tl, late, _ = series(cols, "TELEMETRY", "late_ticks")
        twin = ax.twinx()
        twin.step(tl, late, where="post", color="C5", label="late ticks")
        twin.set_ylabel("late ticks (count)")
    else:
        empty(ax, "TELEMETRY")
    ax.set_xlabel("time since the first frame [s]")
    plotting.save(fig, os.path.join(out, "replay.png"))


if __name__ == "__main__":
    main(sys.argv[1])
