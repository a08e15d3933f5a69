#!/usr/bin/env python3
"""Plots of a `walkreach sim` run (docs/sim.md "Log format").

usage: plot_sim.py DIR     reads DIR/log.csv, DIR/frames.csv and DIR/metrics.json, writes
  DIR/zmp.png           reference, measured (ankle F/T) and multibody ZMP, CoM projection; x and y
  DIR/com.png           CoM position and waist height
  DIR/torques.png       leg and chest joint torques, ankle pitch against the 30 N m line (paper Fig. 15)
  DIR/foot_forces.png   normal ground reaction per foot, their sum against m g, the 800 N line (Fig. 16)
  DIR/stick.png         stick figure (side and front views) at several instants; walks: with the cabinet
and for a walk (log.csv has a `state` column >= 0) also
  DIR/zmp_walk.png      ZMP x and y against time (paper Fig. 11): WPG reference, measured, multibody,
                        planned CoM; the controller states shaded
  DIR/footsteps.png     top view: sole outlines at each landing, CoM, measured ZMP and planned CoM paths,
                        the cabinet and the object's final position
  DIR/hands.png         simulated hands x, y, z against the IK's hand targets (while reaching/holding),
                        the drawer opening
  DIR/walk.gif          animated side view of the run: stick figure, cabinet with the drawer, object
                        (skipped with a message when Pillow is missing)
"""
import importlib.util
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402
from plotting import SOLE_LENGTH, SOLE_WIDTH, np, plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

# control::WalkState
STATE_NAMES = {-1: "no walk", 0: "standing", 1: "walking", 2: "reaching", 3: "holding", 4: "returning",
               5: "stopped"}
STATE_COLOURS = {1: "#cfe2f3", 2: "#fde9c4", 3: "#d9ead3", 4: "#ead1dc", 5: "#e0e0e0"}
OBJECT_SIZE = 0.06  # [m] sim::SceneConfig::object_size (not in metrics.json)


# ---- loading ---------------------------------------------------------------------------------

def col(header, rows, name):
    return rows[:, header.index(name)]


def read_frames(path):
    with open(path) as f:
        names = f.readline().strip().split(",")[1:]
        parents = [int(x) for x in f.readline().strip().split(",")[1:]]
        f.readline()
        data = np.array([[float(x) for x in line.split(",")] for line in f if line.strip()])
    if data.size == 0:
        data = np.zeros((0, 1 + 3 * len(names)))
    return names, parents, data


def is_walk(header, rows):
    return "state" in header and bool(np.any(col(header, rows, "state") >= 0))


def nearest_rows(t_log, times):
    """Index of the log row nearest to each of `times`."""
    i = np.clip(np.searchsorted(t_log, times), 1, len(t_log) - 1)
    return np.where(np.abs(t_log[i - 1] - times) <= np.abs(t_log[i] - times), i - 1, i)


def frame_points(frames):
    """(n frames, n points, 3) array of the frames.csv points."""
    return frames[:, 1:].reshape(frames.shape[0], -1, 3)


# ---- shared drawing helpers ------------------------------------------------------------------

def state_spans(t, state):
    """Contiguous (t_start, t_end, state) runs."""
    s = state.astype(int)
    cuts = np.flatnonzero(np.diff(s)) + 1
    starts = np.r_[0, cuts]
    ends = np.r_[cuts, len(s)]
    return [(t[a], t[min(b, len(t) - 1)], s[a]) for a, b in zip(starts, ends)]


def shade_states(ax, t, state):
    """Light background per controller state; returns the legend patches of the states shown."""
    shown = {}
    for t0, t1, s in state_spans(t, state):
        if s in STATE_COLOURS:
            ax.axvspan(t0, t1, color=STATE_COLOURS[s], lw=0, zorder=0)
            shown[s] = Patch(color=STATE_COLOURS[s], label=STATE_NAMES[s])
    return [shown[s] for s in sorted(shown)]


def mark_fall(ax, metrics):
    if metrics.get("fell") and metrics.get("fall_time_s") is not None:
        ax.axvline(metrics["fall_time_s"], color="r", lw=1, ls=":")


def cabinet_side(ax, scene, opening=0.0, zorder=1):
    """Side view (x-z) of the cabinet body and the drawer as sim/scene.cpp builds them.
    Returns the drawer's moving patches (front box, panel, handle) for set_drawer()."""
    d, zt, h, depth = (scene["drawer_front_x_m"], scene["drawer_top_height_m"], scene["drawer_height_m"],
                       scene["drawer_depth_m"])
    ax.add_patch(Rectangle((d, 0.0), depth + 0.04, zt + 0.05, fc="0.93", ec="0.45", lw=1, zorder=zorder))
    box = Rectangle((d, zt - h), depth, h, fc="#e8d2b0", ec="#8b5a2b", lw=1, zorder=zorder + 1)
    panel = Rectangle((d - 0.02, zt - h), 0.02, h, fc="#8b5a2b", ec="none", zorder=zorder + 2)
    hz = zt - scene.get("handle_height_below_top_m", 0.07)
    handle = Rectangle((d - 0.075, hz - 0.0125), 0.055, 0.025, fc="0.3", ec="none", zorder=zorder + 2)
    moving = (box, panel, handle)
    for p in moving:
        ax.add_patch(p)
    set_drawer(moving, scene, opening)
    return moving


def set_drawer(moving, scene, opening):
    d = scene["drawer_front_x_m"] - max(0.0, opening)
    box, panel, handle = moving
    box.set_x(d)
    panel.set_x(d - 0.02)
    handle.set_x(d - 0.075)


def object_square(ax, x, z, zorder=5):
    sq = Rectangle((x - OBJECT_SIZE / 2, z - OBJECT_SIZE / 2), OBJECT_SIZE, OBJECT_SIZE, fc="#d62728",
                   ec="k", lw=0.5, zorder=zorder)
    ax.add_patch(sq)
    return sq


def limb_colours(names, parents):
    """Per segment (child point) colour: right limbs red, left limbs blue, trunk and head black."""
    out = []
    for i, p in enumerate(parents):
        if p < 0:
            continue
        n = names[i]
        out.append("#d62728" if n.startswith(("RARM", "RLEG")) else "#1f77b4" if n.startswith(("LARM", "LLEG"))
                   else "k")
    return out


def segments(pts, parents, a):
    """Stick segments in the (axis a, z) plane."""
    return [[(pts[p, a], pts[p, 2]), (pts[i, a], pts[i, 2])] for i, p in enumerate(parents) if p >= 0]


# ---- plots of every run ----------------------------------------------------------------------

def plot_zmp(out, header, rows, t):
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
    plotting.save(fig, os.path.join(out, "zmp.png"))


def plot_com(out, header, rows, t):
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
    plotting.save(fig, os.path.join(out, "com.png"))


def plot_torques(out, header, rows, t):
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
    plotting.save(fig, os.path.join(out, "torques.png"))


def plot_foot_forces(out, header, rows, t):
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
    plotting.save(fig, os.path.join(out, "foot_forces.png"))


def plot_stick(out, parents, frames, walk=None):
    """walk: None, or (header, rows, scene) to draw the cabinet (scene may be None) and the object
    in the side views, which then reach further ahead of the robot."""
    n_shots = min(8, frames.shape[0])
    picks = np.linspace(0, frames.shape[0] - 1, n_shots).astype(int)
    fig, axes = plt.subplots(2, n_shots, figsize=(2.2 * n_shots, 6.5), squeeze=False)
    if walk is not None:
        header, rows, scene = walk
        log_idx = nearest_rows(col(header, rows, "t"), frames[picks, 0])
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
            if walk is not None and r == 0:
                k = log_idx[c]
                if scene:
                    cabinet_side(ax, scene, col(header, rows, "drawer_opening")[k], zorder=0)
                    object_square(ax, col(header, rows, "object.x")[k], col(header, rows, "object.z")[k], zorder=3)
                ax.set_xlim(centre - 0.5, centre + 1.3)
            ax.set_ylim(-0.05, 1.6)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            ax.set_title(f"t={row[0]:.1f} s, {'side' if r == 0 else 'front'}", fontsize=7)
            ax.set_xlabel(f"{label} [m]", fontsize=7)
    title = "Stick figure: side view (x-z) and front view (y-z)"
    if walk is not None and walk[2]:
        title += "; the cabinet, the drawer and the object (red) in the side view"
    fig.suptitle(title)
    plotting.save(fig, os.path.join(out, "stick.png"))


# ---- walk plots ------------------------------------------------------------------------------

def robust_limits(whole, spiky, pad=0.08):
    """y limits spanning the `whole` series entirely and the `spiky` ones between their 0.5 and
    99.5 percentiles; True as well when some spiky sample is off that scale."""
    lo = min([np.nanmin(v) for v in whole] + [np.nanpercentile(v, 0.5) for v in spiky])
    hi = max([np.nanmax(v) for v in whole] + [np.nanpercentile(v, 99.5) for v in spiky])
    margin = pad * max(hi - lo, 1e-6)
    lo, hi = lo - margin, hi + margin
    clipped = any(np.nanmin(v) < lo or np.nanmax(v) > hi for v in spiky)
    return (lo, hi), clipped


def legend_on_top(fig, axes0, patches, metrics, ncol):
    """One figure legend above the panels: the first panel's lines, the fall line, the state patches."""
    lines, labels = axes0.get_legend_handles_labels()
    if metrics.get("fell") and metrics.get("fall_time_s") is not None:
        lines.append(plt.Line2D([], [], color="r", lw=1, ls=":"))
        labels.append(f"fall detected ({metrics['fall_time_s']:.2f} s)")
    lines += patches
    labels += [p.get_label() for p in patches]
    fig.legend(lines, labels, loc="upper center", bbox_to_anchor=(0.5, 0.955), ncol=ncol, fontsize=8,
               frameon=False)


def plot_zmp_walk(out, header, rows, t, metrics):
    state = col(header, rows, "state")
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    for ax, a, scale, unit in ((axes[0], "x", 1.0, "m"), (axes[1], "y", 1e3, "mm")):
        patches = shade_states(ax, t, state)
        ref, meas = scale * col(header, rows, "zmp_ref." + a), scale * col(header, rows, "zmp." + a)
        mb, plan = scale * col(header, rows, "zmp_mb." + a), scale * col(header, rows, "com_plan." + a)
        ax.plot(t, ref, "k--", lw=1.2, label="reference (WPG)")
        ax.plot(t, mb, color="C1", lw=0.9, alpha=0.7, label="multibody (kinematics)")
        ax.plot(t, meas, color="C0", lw=0.8, label="measured (ankle F/T)")
        ax.plot(t, plan, color="C2", lw=0.7, label="planned CoM (WPG)")
        mark_fall(ax, metrics)
        ylim, clipped = robust_limits([ref, plan], [meas, mb])
        ax.set_ylim(*ylim)
        if clipped:
            ax.text(0.995, 0.03, "spikes beyond the axis clipped", transform=ax.transAxes, ha="right",
                    fontsize=7, color="0.3")
        ax.set_ylabel(f"ZMP {a} [{unit}]")
        ax.grid(alpha=0.3)
    legend_on_top(fig, axes[0], patches, metrics, ncol=5)
    axes[1].set_xlabel("t [s]")
    axes[1].set_xlim(t[0], t[-1])
    fig.suptitle("Walk: ZMP, world frame (paper Fig. 11)")
    plotting.save(fig, os.path.join(out, "zmp_walk.png"), rect=(0, 0, 1, 0.91))


def landings(sole_xyz, still=0.005, z_max=0.04, new=0.02):
    """Sole positions where a foot comes to rest: runs of frames moving less than `still` [m] per
    frame while below `z_max`; a run counts when its median xy is `new` [m] from the previous one.
    Returns [(frame index where the run starts, x, y)]."""
    n = sole_xyz.shape[0]
    if n == 0:
        return []
    step = np.r_[np.inf, np.linalg.norm(np.diff(sole_xyz[:, :2], axis=0), axis=1)]
    resting = (step < still) | (np.arange(n) == 0)
    resting &= sole_xyz[:, 2] < z_max
    out = []
    k = 0
    while k < n:
        if not resting[k]:
            k += 1
            continue
        e = k
        while e + 1 < n and resting[e + 1]:
            e += 1
        xy = np.median(sole_xyz[k:e + 1, :2], axis=0)
        if not out or np.hypot(xy[0] - out[-1][1], xy[1] - out[-1][2]) > new:
            out.append((k, xy[0], xy[1]))
        k = e + 1
    return out


def plot_footsteps(out, header, rows, names, frames, metrics):
    pts = frame_points(frames)
    feet = []
    for name, label, colour in (("RLEG_SOLE", "right sole", "#d62728"), ("LLEG_SOLE", "left sole", "#1f77b4")):
        if name in names and pts.shape[0] > 0:
            feet.append((label, colour, landings(pts[:, names.index(name), :])))
    com = np.c_[col(header, rows, "com.x"), col(header, rows, "com.y")]
    plan = np.c_[col(header, rows, "com_plan.x"), col(header, rows, "com_plan.y")]
    zmp = np.c_[col(header, rows, "zmp.x"), col(header, rows, "zmp.y")]
    zmp[col(header, rows, "fz_sum") <= 50.0] = np.nan
    obj = (col(header, rows, "object.x")[-1], col(header, rows, "object.y")[-1]) if "object.x" in header else None
    scene = metrics.get("scene")
    if obj is not None and not scene:
        obj = None  # no scene: the object columns are zero

    # data extent -> figure size
    xs = [com[:, 0], plan[:, 0], zmp[:, 0]]
    ys = [com[:, 1], plan[:, 1], zmp[:, 1]]
    for _, _, steps in feet:
        for _, x, y in steps:
            xs.append(np.array([x - SOLE_LENGTH / 2, x + SOLE_LENGTH / 2]))
            ys.append(np.array([y - SOLE_WIDTH / 2, y + SOLE_WIDTH / 2]))
    if scene:
        d, yc, w, depth = (scene["drawer_front_x_m"], scene["lateral_offset_m"], scene["drawer_width_m"],
                           scene["drawer_depth_m"])
        xs.append(np.array([d, d + depth]))
        ys.append(np.array([yc - w / 2, yc + w / 2]))
    if obj is not None:
        xs.append(np.array([obj[0]]))
        ys.append(np.array([obj[1]]))
    allx, ally = np.concatenate(xs), np.concatenate(ys)
    x0, x1 = np.nanmin(allx) - 0.08, np.nanmax(allx) + 0.08
    y0, y1 = np.nanmin(ally) - 0.08, np.nanmax(ally) + 0.08
    scale = min(12.0 / (x1 - x0), 7.0 / (y1 - y0))  # [in/m]
    fig, ax = plt.subplots(figsize=(max(6.0, (x1 - x0) * scale + 1.0), (y1 - y0) * scale + 1.8))

    handles = []
    for label, colour, steps in feet:
        for n, (k, x, y) in enumerate(steps):
            ax.add_patch(Rectangle((x - SOLE_LENGTH / 2, y - SOLE_WIDTH / 2), SOLE_LENGTH, SOLE_WIDTH,
                                   fc=colour, alpha=0.15, ec=colour, lw=1.2, zorder=2))
            ax.text(x, y, f"{frames[k, 0]:.1f}", ha="center", va="center", fontsize=6, color=colour, zorder=6)
        handles.append(Patch(fc=colour, alpha=0.4, ec=colour, label=f"{label} at rest ({len(steps)}; t [s])"))
    if scene:
        ax.add_patch(Rectangle((d, yc - w / 2), depth, w, fc="#e8d2b0", ec="#8b5a2b", lw=1.5, zorder=1))
        ax.plot([d, d], [yc - w / 2, yc + w / 2], color="#8b5a2b", lw=4, zorder=1)
        handles.append(Patch(fc="#e8d2b0", ec="#8b5a2b", label="cabinet (drawer, front thick)"))
    handles += ax.plot(com[:, 0], com[:, 1], "k", lw=1.5, zorder=4, label="CoM")
    handles += ax.plot(plan[:, 0], plan[:, 1], "--", color="C2", lw=1.2, zorder=4, label="planned CoM (WPG)")
    handles += ax.plot(zmp[:, 0], zmp[:, 1], color="C1", lw=0.6, alpha=0.8, zorder=3,
                       label="measured ZMP (F/T, while Fz > 50 N)")
    if obj is not None:
        handles += ax.plot([obj[0]], [obj[1]], "s", color="#d62728", mec="k", ms=7, zorder=5,
                           label="object, final")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.18 * 4.0 / fig.get_size_inches()[1]),
              ncol=4, fontsize=8, frameon=False)
    title = "Walk, top view: soles where the feet came to rest, CoM and ZMP paths"
    if metrics.get("fell"):
        title += f" (fell at {metrics.get('fall_time_s', float('nan')):.2f} s)"
    ax.set_title(title, fontsize=10)
    fig.savefig(os.path.join(out, "footsteps.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)


def hand_task_runs(header, rows, side):
    """Rows where that hand's target is set: until its task starts the log holds the unset target
    (the plan frame's zero shifted to the world), i.e. the first row's value."""
    target = np.c_[[col(header, rows, f"hand_target_{side}.{a}") for a in "xyz"]].T
    return np.any(np.abs(target - target[0]) > 1e-6, axis=1)


def plot_hands(out, header, rows, t, metrics):
    state = col(header, rows, "state")
    task = (state == 2) | (state == 3)
    fig, axes = plt.subplots(4, 1, figsize=(11, 8), sharex=True, gridspec_kw={"height_ratios": [1, 1, 1, 0.6]})
    for ax, a in zip(axes[:3], "xyz"):
        patches = shade_states(ax, t, state)
        for side, colour, name in (("r", "#d62728", "right"), ("l", "#1f77b4", "left")):
            ax.plot(t, col(header, rows, f"hand_{side}.{a}"), color=colour, lw=1.1, label=f"{name} hand (sim)")
            target = np.where(task & hand_task_runs(header, rows, side), col(header, rows, f"hand_target_{side}.{a}"),
                              np.nan)
            ax.plot(t, target, "--", color=colour, lw=1.1, alpha=0.8, label=f"{name} hand target (IK)")
        mark_fall(ax, metrics)
        ax.set_ylabel(f"hand {a} [m]")
        ax.grid(alpha=0.3)
    opening = 1e3 * np.maximum(col(header, rows, "drawer_opening"), 0.0)
    axes[3].plot(t, opening, "k", lw=1.1, label="drawer opening")
    top = max(20.0, 1.1 * np.nanmax(opening))
    axes[3].set_ylim(-0.05 * top, top)
    shade_states(axes[3], t, state)
    mark_fall(axes[3], metrics)
    axes[3].set_ylabel("drawer\nopening [mm]")
    axes[3].set_xlabel("t [s]")
    axes[3].grid(alpha=0.3)
    axes[3].set_xlim(t[0], t[-1])
    legend_on_top(fig, axes[0], patches, metrics, ncol=5)
    fig.suptitle("Walk: hands (RARM_HAND, LARM_HAND) and the IK's hand targets (while that hand's task runs), world")
    plotting.save(fig, os.path.join(out, "hands.png"), rect=(0, 0, 1, 0.93))


def pillow_writer():
    """matplotlib's Pillow GIF writer class, or None (matplotlib says it is available even without PIL)."""
    from matplotlib import animation

    if importlib.util.find_spec("PIL") is None:
        return None
    if not animation.writers.is_available("pillow"):
        return None
    return animation.PillowWriter


def write_gif(out, header, rows, names, parents, frames, metrics, writer_class):
    from matplotlib import animation

    pts = frame_points(frames)
    step = 2 if frames.shape[0] > 400 else 1
    picks = np.arange(0, frames.shape[0], step)
    frame_dt = np.median(np.diff(frames[:, 0])) * step if frames.shape[0] > 1 else 0.1
    fps = float(np.clip(round(1.0 / frame_dt), 10, 20))
    t_log = col(header, rows, "t")
    k_log = nearest_rows(t_log, frames[picks, 0])
    state = col(header, rows, "state")
    opening = col(header, rows, "drawer_opening")
    scene = metrics.get("scene")

    # fixed view of the whole run
    xs = pts[:, :, 0]
    x0, x1 = np.nanmin(xs) - 0.3, np.nanmax(xs) + 0.3
    if scene:
        x0 = min(x0, scene["drawer_front_x_m"] - 0.4)
        x1 = max(x1, scene["drawer_front_x_m"] + scene["drawer_depth_m"] + 0.15)
    x0, x1 = max(x0, -1.0), min(x1, (scene["drawer_front_x_m"] + 1.5) if scene else x1)
    z0, z1 = -0.05, 1.65
    width = 8.0
    height = min(6.0, max(2.5, width * (z1 - z0) / (x1 - x0) + 0.6))
    fig, ax = plt.subplots(figsize=(width, height))
    fig.subplots_adjust(left=0.07, right=0.99, bottom=0.12, top=0.9)
    ax.axhline(0, color="0.5", lw=1)
    moving = cabinet_side(ax, scene, opening[k_log[0]], zorder=0) if scene else None
    obj = object_square(ax, col(header, rows, "object.x")[k_log[0]], col(header, rows, "object.z")[k_log[0]],
                        zorder=3) if scene else None
    sticks = LineCollection([], colors=limb_colours(names, parents), lw=1.8, zorder=4)
    ax.add_collection(sticks)
    (joints,) = ax.plot([], [], "k.", ms=2.5, zorder=5)
    (com_mark,) = ax.plot([], [], "^", color="C2", ms=6, zorder=5, label="CoM ground projection")
    (targets,) = ax.plot([], [], "x", color="m", ms=6, mew=1.5, zorder=6, label="hand targets (IK)")
    state_task = (state == 2) | (state == 3)
    target_xz = {side: (col(header, rows, f"hand_target_{side}.x"), col(header, rows, f"hand_target_{side}.z"),
                        state_task & hand_task_runs(header, rows, side)) for side in "rl"}
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("z [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.2)
    ax.plot([], [], color="#d62728", lw=1.8, label="right arm and leg")
    ax.plot([], [], color="#1f77b4", lw=1.8, label="left arm and leg")
    ax.legend(loc="upper left", fontsize=7, frameon=False, ncol=4)
    title = ax.set_title("", fontsize=10)
    com_x = col(header, rows, "com.x")
    fall_t = metrics.get("fall_time_s") if metrics.get("fell") else None

    def update(n):
        f = picks[n]
        k = k_log[n]
        p = pts[f]
        sticks.set_segments(segments(p, parents, 0))
        joints.set_data(p[:, 0], p[:, 2])
        com_mark.set_data([com_x[k]], [0.0])
        tx = [v[0][k] for v in target_xz.values() if v[2][k]]
        tz = [v[1][k] for v in target_xz.values() if v[2][k]]
        targets.set_data(tx, tz)
        if moving is not None:
            set_drawer(moving, scene, opening[k])
            obj.set_xy((col(header, rows, "object.x")[k] - OBJECT_SIZE / 2,
                        col(header, rows, "object.z")[k] - OBJECT_SIZE / 2))
        s = STATE_NAMES.get(int(state[k]), str(int(state[k])))
        fallen = ""
        if fall_t is not None and frames[f, 0] >= fall_t - frame_dt:
            fallen = f"   fall detected at {fall_t:.2f} s"
        title.set_text(f"t = {frames[f, 0]:5.2f} s   {s}   drawer opening {1e3 * max(0.0, opening[k]):.0f} mm{fallen}")
        return sticks, joints, com_mark, targets, title

    anim = animation.FuncAnimation(fig, update, frames=len(picks), blit=False)
    anim.save(os.path.join(out, "walk.gif"), writer=writer_class(fps=fps), dpi=90)
    plt.close(fig)


# ---- main ------------------------------------------------------------------------------------

def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    header, rows = plotting.read_csv(os.path.join(out, "log.csv"))
    if rows.shape[0] == 0:
        print("plot_sim.py: empty log", file=sys.stderr)
        return 1
    t = col(header, rows, "t")
    walk = is_walk(header, rows)
    metrics = plotting.read_json(os.path.join(out, "metrics.json")) if walk else {}

    plot_zmp(out, header, rows, t)
    plot_com(out, header, rows, t)
    plot_torques(out, header, rows, t)
    plot_foot_forces(out, header, rows, t)
    names, parents, frames = read_frames(os.path.join(out, "frames.csv"))
    if frames.shape[0] > 0:
        plot_stick(out, parents, frames, (header, rows, metrics.get("scene")) if walk else None)
    if walk:
        plot_zmp_walk(out, header, rows, t, metrics)
        plot_footsteps(out, header, rows, names, frames, metrics)
        plot_hands(out, header, rows, t, metrics)
        writer = pillow_writer()
        if writer is None:
            print("plot_sim.py: matplotlib's Pillow writer is unavailable (Debian: apt-get install python3-pil);"
                  " walk.gif not written", file=sys.stderr)
        elif frames.shape[0] > 0:
            write_gif(out, header, rows, names, parents, frames, metrics, writer)
    print("plots written to", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
