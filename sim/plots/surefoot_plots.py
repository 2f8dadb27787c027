#!/usr/bin/python3
"""Plots of Surefoot's simulation runs and suites, as PNG files (matplotlib).

Run by `surefoot-sim plot RUN_DIR` and `surefoot-sim eval SUITE` (sim/eval/plots.h) with Debian's
/usr/bin/python3 and python3-matplotlib; also usable directly:

    surefoot_plots.py run RUN_DIR [--out DIR] [--probe K]
    surefoot_plots.py suite EVAL_DIR [--out DIR]

A run folder is what `surefoot-sim run` writes: telemetry.csv (sim/telemetry.h, plus the
controller's `ctl_*` columns of a probing walk), metrics.json (with a "probing" record for a
probing walk) and terrain.json (sim/eval/terrain_json.h). Figures of a run:

  path.png  the base path over a top view of the terrain, every foothold marked by its probe
            verdict (or, for a walk that does not probe, every touch-down from ground truth);
  fig7.png  (probing walks) per probe (up to four: the first of each verdict, then the earliest;
            --all-probes: all, four to a file), the GRF envelope against the MPC's planned force, and the
            CoM projection inside the polygon of the non-probing legs (the paper's Fig. 7);
  fig8.png  (probing walks) envelope, MPC force and the force estimated from joint torques on
            one time axis, for one probe (the paper's Fig. 8);
  phases.png (probing walks) each leg's phase of the probing state machine over time, with the
            probes' verdicts;
  probes.png (probing walks, from metrics.json's probing log) each envelope force against the
            force the foot pressed with, and each probe's foot displacement, by verdict;
  stance_loads.png (probing walks) per probe, each stance foot's peak normal force (estimated
            from joint torques) against what its foothold is trusted with (its probe, ctl_trust_*):
            the diagonal foot of the pressing one carries most of the press.

An eval folder holds summary.json (sim/eval/summary.h); its figure is suite.png: success rate and
crossing time per scenario and variant, side by side.

Exit codes: 0 written, 1 a folder or file that cannot be read, 2 bad arguments, 4 matplotlib
(or numpy) missing.
"""

import argparse
import csv
import json
import math
import os
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Patch, Polygon
except ImportError as error:  # pragma: no cover - exercised by the C++ test with python3 -S
    sys.stderr.write(
        "surefoot_plots: matplotlib is missing for %s (%s); on Debian: "
        "apt-get install python3-matplotlib\n" % (sys.executable, error))
    sys.exit(4)

LEGS = ["FR", "FL", "RR", "RL"]
# The probing state machine's phase codes in telemetry (ctl_phase_<leg>; probing/probing_types.h,
# LegPhase); -1 outside a probing walk.
PHASES = ["stance", "pre_opt", "send", "opt", "move", "detect_contact", "probe", "probe_around",
          "leg_up", "return_safe"]
PHASE_PROBE = 6
PHASE_PROBE_AROUND = 7
PHASE_RETURN_SAFE = 9
VERDICT_STYLE = {
    "safe": dict(marker="o", color="#1a9850", label="probed: safe"),
    "collapsed": dict(marker="X", color="#d73027", label="probed: collapsed"),
    "no_contact": dict(marker="^", color="#fc8d59", label="probed: no contact"),
}
KIND_COLOUR = {"static": "#b0b0b0", "plank": "#d8b27a", "rock": "#8c6d4f", "foam": "#f2e394"}
ENVELOPE = "#ff7f0e"  # orange, as in the paper
MPC = "#1f77b4"  # blue
ESTIMATE = "#d62728"  # red, dashed
CONTACT_FORCE_N = 20.0  # a true foot force above this is a touch-down (ground truth only)


class InputError(Exception):
    """A run or eval folder that cannot be read."""


# ---- reading ----

class Telemetry:
    """telemetry.csv as columns: t.col("base_x") -> numpy array; t.has("ctl_com_x")."""

    def __init__(self, path):
        if not os.path.isfile(path):
            raise InputError("%s: missing (not a run folder of surefoot-sim run?)" % path)
        with open(path, newline="") as f:
            reader = csv.reader(f)
            try:
                self.names = next(reader)
            except StopIteration:
                raise InputError("%s: empty" % path)
        self.index = {name: i for i, name in enumerate(self.names)}
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        if data.size == 0:
            data = np.zeros((0, len(self.names)))
        if data.shape[1] != len(self.names):
            raise InputError("%s: %d columns in rows, %d names" % (path, data.shape[1], len(self.names)))
        self.data = data

    def has(self, name):
        return name in self.index

    def col(self, name):
        return self.data[:, self.index[name]]

    def __len__(self):
        return self.data.shape[0]


def read_json(path, required=True):
    if not os.path.isfile(path):
        if required:
            raise InputError("%s: missing" % path)
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except ValueError as error:
        raise InputError("%s: not valid JSON: %s" % (path, error))


# ---- geometry ----

def convex_hull(points):
    """Andrew's monotone chain over 2D points; counter-clockwise, no repeats."""
    pts = sorted(set(map(tuple, points)))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def box_outline(box):
    """The top-view outline (xy, m) of a terrain.json box: the hull of its corners."""
    c = np.array(box["centre"], dtype=float)
    h = 0.5 * np.array(box["size"], dtype=float)
    R = np.array(box["R_WG"], dtype=float)
    corners = [c + R @ (h * np.array([sx, sy, sz]))
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    return convex_hull([(p[0], p[1]) for p in corners])


def draw_terrain(ax, terrain):
    drawn = set()
    boxes = sorted(terrain.get("boxes", []), key=lambda b: b["centre"][2] + 0.5 * b["size"][2])
    for box in boxes:  # lowest first, so that tops cover what is under them
        kind = box.get("kind", "static")
        label = None if kind in drawn else "terrain: " + kind
        drawn.add(kind)
        ax.add_patch(Polygon(box_outline(box), closed=True, facecolor=KIND_COLOUR.get(kind, "#cccccc"),
                             edgecolor="#555555", linewidth=0.5, alpha=0.8, label=label))
    for sphere in terrain.get("spheres", []):
        kind = sphere.get("kind", "rock")
        label = None if kind in drawn else "terrain: " + kind
        drawn.add(kind)
        ax.add_patch(Circle(sphere["centre"][:2], sphere["radius"], facecolor=KIND_COLOUR.get(kind, "#cccccc"),
                            edgecolor="#555555", linewidth=0.5, alpha=0.8, label=label))


def touchdowns(t):
    """Ground-truth touch-downs (time, leg, x, y): the true foot force rising past a threshold."""
    out = []
    if len(t) == 0:
        return out
    time = t.col("time")
    for k, leg in enumerate(LEGS):
        names = ["foot_%s_%s" % (leg, a) for a in ("fx", "fy", "fz", "px", "py")]
        if not all(t.has(n) for n in names):
            continue
        force = np.sqrt(t.col(names[0]) ** 2 + t.col(names[1]) ** 2 + t.col(names[2]) ** 2)
        on = force > CONTACT_FORCE_N
        rising = np.flatnonzero(on[1:] & ~on[:-1]) + 1
        for i in rising:
            out.append((time[i], k, t.col(names[3])[i], t.col(names[4])[i]))
    return out


# ---- probes in telemetry ----

def probe_intervals(t):
    """Contiguous (leg, first row, last row) spans where the probing leg is in PROBE or
    PROBE_AROUND, from the controller's columns; [] for a walk that does not probe."""
    if not t.has("ctl_probing_leg") or len(t) == 0:
        return []
    leg = t.col("ctl_probing_leg")
    phases = {k: t.col("ctl_phase_" + name) for k, name in enumerate(LEGS) if t.has("ctl_phase_" + name)}
    active = np.zeros(len(t), dtype=bool)
    for i in range(len(t)):
        k = leg[i]
        if np.isfinite(k) and k >= 0 and int(k) in phases:
            active[i] = phases[int(k)][i] in (PHASE_PROBE, PHASE_PROBE_AROUND)
    spans = []
    i = 0
    while i < len(t):
        if not active[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(t) and active[j + 1] and leg[j + 1] == leg[i]:
            j += 1
        spans.append((int(leg[i]), i, j))
        i = j + 1
    return spans


def log_entry_for(log, leg, t0, t1):
    """The probing-log entry of `leg` whose time lies in (or is nearest to) [t0, t1]."""
    best, best_gap = None, math.inf
    for entry in log:
        if entry.get("leg") != leg:
            continue
        ts = entry.get("t_s", math.nan)
        gap = 0.0 if t0 <= ts <= t1 else min(abs(ts - t0), abs(ts - t1))
        if gap < best_gap:
            best, best_gap = entry, gap
    return best if best_gap < 1.0 else None


def choose_probes(spans, entries, count):
    """Up to `count` probe spans: the first of each verdict first, then the earliest others."""
    chosen, seen = [], set()
    for i, entry in enumerate(entries):
        verdict = entry.get("verdict") if entry else None
        if verdict not in seen:
            seen.add(verdict)
            chosen.append(i)
    for i in range(len(spans)):
        if i not in chosen:
            chosen.append(i)
    return sorted(chosen[:count])


# ---- run figures ----

def title_of(metrics):
    if not metrics:
        return ""
    variant = metrics.get("variant") or metrics.get("controller", "")
    text = "%s, seed %s, %s: %s at %.1f s" % (metrics.get("scenario", "?"), metrics.get("seed", "?"),
                                             variant, metrics.get("outcome", "?"),
                                             metrics.get("time_s") or 0.0)
    return text


def plot_path(t, metrics, terrain, out):
    fig, ax = plt.subplots(figsize=(11, 5.5))
    if terrain:
        draw_terrain(ax, terrain)
    x, y = t.col("base_x"), t.col("base_y")
    ax.plot(x, y, color="black", linewidth=1.2, label="base path (ground truth)")
    if len(t):
        ax.plot(x[0], y[0], "s", color="black", markersize=6, label="start")
    counts = {}
    probing = (metrics or {}).get("probing")
    if probing and probing.get("log"):
        # The log is in the controller's odometry frame, whose origin is the base's start
        # (yaw 0 at the start): shifted into W by the start, as the terrain and the path are.
        x0 = float((metrics or {}).get("start_x_m") or 0.0)
        y0 = float((metrics or {}).get("start_y_m") or 0.0)
        for entry in probing["log"]:
            verdict = entry.get("verdict", "?")
            style = VERDICT_STYLE.get(verdict, dict(marker="s", color="grey", label="probed: " + verdict))
            label = None if verdict in counts else style["label"]
            counts[verdict] = counts.get(verdict, 0) + 1
            p = entry.get("p_WF", [math.nan] * 3)
            ax.plot(p[0] + x0, p[1] + y0, linestyle="none", marker=style["marker"], color=style["color"],
                    markersize=7, markeredgecolor="black", markeredgewidth=0.4, label=label)
        what = ", ".join("%d %s" % (n, v) for v, n in sorted(counts.items()))
        note = "%d footholds probed (%s)" % (sum(counts.values()), what)
    else:
        downs = touchdowns(t)
        if downs:
            ax.plot([d[2] for d in downs], [d[3] for d in downs], linestyle="none", marker=".",
                    color="#555555", markersize=6, label="touch-down, not probed (ground truth)")
        note = "%d touch-downs, none probed (no probing record)" % len(downs)
    trapped = (metrics or {}).get("trapped_legs") or (metrics or {}).get("trapped_feet") or []
    if isinstance(trapped, list) and trapped and len(t):
        time = t.col("time")
        for i, item in enumerate(trapped):
            leg = item.get("leg")
            k = LEGS.index(leg) if leg in LEGS else (leg if isinstance(leg, int) else None)
            if k is None or not t.has("foot_%s_px" % LEGS[k]):
                continue
            start = item.get("start_s", item.get("time_s"))  # trapped_legs / trapped_feet
            row = int(np.argmin(np.abs(time - (start if start is not None else 0.0))))
            ax.plot(t.col("foot_%s_px" % LEGS[k])[row], t.col("foot_%s_py" % LEGS[k])[row], "*",
                    color="magenta", markersize=13, markeredgecolor="black",
                    label="leg trapped under a plank" if i == 0 else None)
    fall_time = (metrics or {}).get("fall_time_s")
    if fall_time is not None and len(t):
        row = int(np.argmin(np.abs(t.col("time") - fall_time)))
        cause = metrics.get("fall_cause") or metrics.get("fall_reason") or "fall"
        ax.plot(x[row], y[row], "X", color="black", markersize=12,
                label="fall at %.1f s (%s)" % (fall_time, cause))
    ax.set_aspect("equal")
    ax.autoscale_view()
    low, high = ax.get_ylim()
    if high - low < 1.2:  # room for the legend's height on a long, narrow course
        middle = 0.5 * (low + high)
        ax.set_ylim(middle - 0.6, middle + 0.6)
    ax.set_xlabel("x [m] (along the course)")
    ax.set_ylabel("y [m]")
    ax.set_title("Base path and footholds: " + title_of(metrics))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.grid(True, linewidth=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return note


def force_axes(t, rows, axes, leg, t0, with_estimate):
    time = t.col("time")[rows] - t0
    for a, axis in enumerate("xyz"):
        ax = axes[a]
        ax.step(time, t.col("ctl_f_probe_" + axis)[rows], where="post", color=ENVELOPE, linewidth=1.8,
                label="GRF envelope (commanded)")
        if t.has("ctl_env_min_" + axis):
            ax.plot(time, t.col("ctl_env_min_" + axis)[rows], color=ENVELOPE, linestyle=":", linewidth=1,
                    label="envelope min / max")
            ax.plot(time, t.col("ctl_env_max_" + axis)[rows], color=ENVELOPE, linestyle=":", linewidth=1)
        ax.plot(time, t.col("ctl_f_mpc_" + axis)[rows], color=MPC, linewidth=1.2, label="MPC force")
        name = "ctl_f_est_%s_%s" % (LEGS[leg], axis)
        if with_estimate and t.has(name):
            ax.plot(time, t.col(name)[rows], color=ESTIMATE, linestyle="--", linewidth=1.2,
                    label="estimated from joint torques")
        ax.set_ylabel("f_%s [N]" % axis)
        ax.grid(True, linewidth=0.3)


def support_axes(t, rows, ax, leg):
    others = [k for k in range(4) if k != leg]
    feet = []
    for k in others:
        fx, fy = "ctl_foot_%s_x" % LEGS[k], "ctl_foot_%s_y" % LEGS[k]
        feet.append((np.nanmean(t.col(fx)[rows]), np.nanmean(t.col(fy)[rows])))
    ax.add_patch(Polygon(convex_hull(feet), closed=True, facecolor="#c6dbef", edgecolor="#08306b",
                         linewidth=1.5, label="non-probing legs' polygon"))
    for (px, py), k in zip(feet, others):
        ax.annotate(LEGS[k], (px, py), fontsize=7, ha="center", va="bottom")
    ax.plot(t.col("ctl_com_x")[rows], t.col("ctl_com_y")[rows], ".", color="#67000d", markersize=3,
            label="CoM projection")
    if t.has("ctl_foot_%s_x" % LEGS[leg]):
        ax.plot(np.nanmean(t.col("ctl_foot_%s_x" % LEGS[leg])[rows]),
                np.nanmean(t.col("ctl_foot_%s_y" % LEGS[leg])[rows]), "o", color=ENVELOPE,
                markeredgecolor="black", label="probing foot")
    margin = np.nanmin(t.col("ctl_sp_margin")[rows]) if t.has("ctl_sp_margin") else math.nan
    ax.set_title("smallest CoM margin %.1f mm" % (1e3 * margin), fontsize=8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, linewidth=0.3)


def probe_label(leg, entry, t0):
    if not entry:
        return "%s probe at %.1f s" % (LEGS[leg], t0)
    return "%s at %.1f s, attempt %s, %s: %s" % (LEGS[leg], t0, entry.get("attempt", "?"),
                                              entry.get("point", "?"), entry.get("verdict", "?"))


def plot_fig7(t, spans, entries, chosen, metrics, out):
    n = len(chosen)
    fig, axes = plt.subplots(n, 4, figsize=(15, 3.0 * n + 0.8), squeeze=False,
                             gridspec_kw=dict(width_ratios=[1, 1, 1, 1.1]))
    for row, i in enumerate(chosen):
        leg, a, b = spans[i]
        rows = slice(a, b + 1)
        t0 = t.col("time")[a]
        force_axes(t, rows, axes[row][:3], leg, t0, with_estimate=False)
        for ax in axes[row][:3]:
            ax.set_xlabel("time from probe start [s]")
        axes[row][0].set_title(probe_label(leg, entries[i], t0), fontsize=9, loc="left")
        support_axes(t, rows, axes[row][3], leg)
    handles, labels = [], []
    for ax in (axes[0][0], axes[0][3]):
        h, l = ax.get_legend_handles_labels()
        handles += h
        labels += l
    fig.tight_layout()
    fig.suptitle("Fig. 7: GRF envelope against the MPC's force, and the CoM in the support polygon "
                 "(%s)" % title_of(metrics), y=1.0 + 0.9 / (3.0 * n + 0.8), fontsize=10)
    fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=6, fontsize=8)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_fig8(t, spans, entries, index, metrics, out):
    leg, a, b = spans[index]
    time = t.col("time")
    pad = 0.3
    rows = np.flatnonzero((time >= time[a] - pad) & (time <= time[b] + pad))
    rows = slice(rows[0], rows[-1] + 1)
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    force_axes(t, rows, axes, leg, 0.0, with_estimate=True)
    for ax in axes:
        ax.axvspan(time[a], time[b], color="#eeeeee", zorder=0)
    axes[2].set_xlabel("time [s]")
    axes[0].legend(loc="upper right", fontsize=8, ncol=2)
    axes[0].set_title("Fig. 8: %s (%s)" % (probe_label(leg, entries[index], time[a]), title_of(metrics)),
                      fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_phases(t, log, metrics, out):
    """Each leg's phase over time (one row per leg), probes marked by verdict at their time."""
    time = t.col("time")
    fig, axes = plt.subplots(4, 1, figsize=(12, 7.5), sharex=True)
    for k, leg in enumerate(LEGS):
        ax = axes[k]
        phase = t.col("ctl_phase_" + leg).copy()
        phase[phase < 0] = np.nan  # not in a probing walk
        ax.step(time, phase, where="post", color="#333333", linewidth=0.9)
        probing = np.isin(phase, (PHASE_PROBE, PHASE_PROBE_AROUND))
        ax.fill_between(time, -0.5, len(PHASES) - 0.5, where=probing, step="post", color=ENVELOPE,
                        alpha=0.25, linewidth=0, label="pressing the envelope" if k == 0 else None)
        for entry in log:
            if entry.get("leg") != k:
                continue
            verdict = entry.get("verdict", "?")
            style = VERDICT_STYLE.get(verdict, dict(marker="s", color="grey", label="probed: " + verdict))
            ax.plot(entry.get("t_s", math.nan), PHASE_PROBE, linestyle="none", marker=style["marker"],
                    color=style["color"], markeredgecolor="black", markeredgewidth=0.4, markersize=6)
        ax.set_yticks(range(len(PHASES)))
        ax.set_yticklabels(PHASES, fontsize=6)
        ax.set_ylim(-0.5, len(PHASES) - 0.5)
        ax.set_ylabel(leg, rotation=0, labelpad=14, fontsize=10)
        ax.grid(True, linewidth=0.3)
    axes[-1].set_xlabel("time [s]")
    handles = [Patch(color=ENVELOPE, alpha=0.25, label="pressing the envelope (probe, probe_around)")]
    for verdict, style in VERDICT_STYLE.items():
        handles.append(plt.Line2D([], [], linestyle="none", marker=style["marker"], color=style["color"],
                                  markeredgecolor="black", label=style["label"]))
    axes[0].set_title("Probing phase of each leg (%s)" % title_of(metrics), fontsize=10)
    fig.tight_layout()
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=4, fontsize=8)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def identity_axes(ax, low, high, label, xlabel, ylabel, title, legend_size):
    """Square axes over [low, high] on both sides with the dashed line y = x, labelled."""
    ax.plot([low, high], [low, high], color="#777777", linewidth=0.8, linestyle="--", label=label)
    ax.set_xlim(low, high)
    ax.set_ylim(low, high)
    ax.set_aspect("equal")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=legend_size, loc="upper left")


def plot_probe_forces(log, metrics, out):
    """From the probing log: every envelope force against the force pressed (per axis), and
    every probe's foot displacement over time."""
    fig, (ax_f, ax_d) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw=dict(width_ratios=[1, 1.3]))
    markers = {"x": "<", "y": "v", "z": "o"}
    low, high = 0.0, 0.0
    seen = set()
    for entry in log:
        verdict = entry.get("verdict", "?")
        colour = VERDICT_STYLE.get(verdict, dict(color="grey"))["color"]
        envelope, applied = entry.get("envelope_W") or [], entry.get("applied_W") or []
        for f_env, f_app in zip(envelope, applied):
            for a, axis in enumerate("xyz"):
                e, p = f_env[a], f_app[a]
                if e is None or p is None:
                    continue
                label = None
                if (verdict, axis) not in seen:
                    seen.add((verdict, axis))
                    label = "%s, f_%s" % (verdict, axis)
                ax_f.plot(e, p, linestyle="none", marker=markers[axis], color=colour, markersize=5,
                          markeredgecolor="black", markeredgewidth=0.3, alpha=0.8, label=label)
                low, high = min(low, e, p), max(high, e, p)
    pad = 0.05 * (high - low) + 1.0
    identity_axes(ax_f, low - pad, high + pad, "pressed = envelope", "envelope force (stride TO) [N]",
                  "force pressed on the foothold [N]", "Envelope forces against the forces pressed", 7)
    counts = {}
    for entry in log:
        verdict = entry.get("verdict", "?")
        style = VERDICT_STYLE.get(verdict, dict(marker="s", color="grey", label="probed: " + verdict))
        label = None if verdict in counts else style["label"]
        counts[verdict] = counts.get(verdict, 0) + 1
        d = entry.get("displacement_m")
        ax_d.plot(entry.get("t_s", math.nan), 1e3 * d if d is not None else math.nan, linestyle="none",
                  marker=style["marker"], color=style["color"], markeredgecolor="black",
                  markeredgewidth=0.4, markersize=7, label=label)
        ax_d.annotate("%s%s" % (LEGS[entry["leg"]] if entry.get("leg") in range(4) else "?",
                                "" if not entry.get("attempt") else " alt %d" % entry["attempt"]),
                      (entry.get("t_s", math.nan), 1e3 * d if d is not None else math.nan), fontsize=6,
                      xytext=(3, 3), textcoords="offset points")
    ax_d.set_xlabel("time of the probe [s]")
    ax_d.set_ylabel("foot displacement while pressing [mm]")
    ax_d.set_title("Foot displacement per probe (%d probes)" % len(log), fontsize=10)
    ax_d.grid(True, linewidth=0.3)
    ax_d.legend(fontsize=8, loc="upper left")
    fig.suptitle("Probing log: " + title_of(metrics), fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return ", ".join("%d %s" % (n, v) for v, n in sorted(counts.items()))


DIAGONAL = {0: 3, 1: 2, 2: 1, 3: 0}  # FR-RL, FL-RR


def plot_stance_loads(t, spans, metrics, out):
    """Per probe of a foothold (a PROBE and PROBE_AROUND span: its five presses), each stance
    foot's peak normal force estimated from joint torques against what its foothold is trusted
    with (ctl_trust_*: the largest normal force it held when probed; NaN, a foothold the walk
    started on, is left out). Returns the summary line, or None when no probe had a trusted
    stance foot."""
    time = t.col("time")
    points = []  # (t0, leg pressing, stance foot, peak N, trusted N)
    for leg, a, b in spans:
        for foot in range(4):
            if foot == leg:
                continue
            trusted = t.col("ctl_trust_" + LEGS[foot])[a]
            if not np.isfinite(trusted) or trusted <= 0.0:
                continue
            peak = np.nanmax(t.col("ctl_f_est_%s_z" % LEGS[foot])[a:b + 1])
            points.append((time[a], leg, foot, peak, trusted))
    if not points:
        return None
    fig, (ax_r, ax_n) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw=dict(width_ratios=[1.4, 1]))
    diagonal = [p for p in points if DIAGONAL[p[1]] == p[2]]
    sides = [p for p in points if DIAGONAL[p[1]] != p[2]]
    for group, style in ((sides, dict(color="#7f7f7f", marker=".", label="the two side feet")),
                         (diagonal, dict(color="#d62728", marker="o", label="the diagonal foot"))):
        if not group:
            continue
        ax_r.plot([p[0] for p in group], [p[3] / p[4] for p in group], linestyle="none",
                  markersize=4, alpha=0.7, **style)
        ax_n.plot([p[4] for p in group], [p[3] for p in group], linestyle="none", markersize=4,
                  alpha=0.7, **style)
    ax_r.axhline(1.0, color="black", linewidth=0.8, linestyle="--", label="= trusted load")
    phases = {k: t.col("ctl_phase_" + name) for k, name in enumerate(LEGS)}
    marked = False
    for k in range(4):
        entering = np.flatnonzero((phases[k][1:] == PHASE_RETURN_SAFE) & (phases[k][:-1] != PHASE_RETURN_SAFE))
        for i in entering:
            ax_r.axvline(time[i + 1], color="#9467bd", linewidth=0.8, linestyle=":",
                         label=None if marked else "a leg enters RETURN_SAFE")
            marked = True
    ax_r.set_xlabel("start of the probe [s]")
    ax_r.set_ylabel("peak normal force / trusted load [-]")
    ax_r.set_title("Stance feet while another foot presses its envelope (per probe)", fontsize=10)
    ax_r.grid(True, linewidth=0.3)
    ax_r.legend(fontsize=8, loc="upper left")
    high = max(max(p[3] for p in points), max(p[4] for p in points)) * 1.05
    identity_axes(ax_n, 0.0, high, "peak = trusted", "trusted load of the foothold (its probe) [N]",
                  "peak normal force during the probe [N]", "Peak load against trusted load", 8)
    fig.suptitle("Stance loads (estimated from joint torques): " + title_of(metrics), fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    ratios = sorted(p[3] / p[4] for p in diagonal)
    if not ratios:
        return "%d stance loads of %d probes, no diagonal foot trusted" % (len(points), len(spans))
    above = sum(1 for r in ratios if r > 1.0)
    return ("%d probes with a trusted diagonal foot: above its trusted load in %d (peak / trusted: "
            "median %.2f, max %.2f)" % (len(ratios), above, ratios[len(ratios) // 2], ratios[-1]))


CONTROLLER_COLUMNS = ["ctl_probing_leg", "ctl_f_probe_x", "ctl_f_probe_y", "ctl_f_probe_z",
                      "ctl_f_mpc_x", "ctl_f_mpc_y", "ctl_f_mpc_z", "ctl_com_x", "ctl_com_y"]


def plot_run(run_dir, out_dir, probe_index, all_probes=False):
    t = Telemetry(os.path.join(run_dir, "telemetry.csv"))
    metrics = read_json(os.path.join(run_dir, "metrics.json"), required=False)
    terrain = read_json(os.path.join(run_dir, "terrain.json"), required=False)
    os.makedirs(out_dir, exist_ok=True)
    note = plot_path(t, metrics, terrain, os.path.join(out_dir, "path.png"))
    print("wrote %s: %s" % (os.path.join(out_dir, "path.png"), note))
    missing = [c for c in CONTROLLER_COLUMNS if not t.has(c)]
    log = ((metrics or {}).get("probing") or {}).get("log") or []
    phases = [c for c in ("ctl_phase_" + leg for leg in LEGS) if t.has(c)]
    if len(phases) == len(LEGS) and len(t) and np.nanmax(t.data[:, [t.index[c] for c in phases]]) >= 0:
        plot_phases(t, log, metrics, os.path.join(out_dir, "phases.png"))
        print("wrote %s: the phases of the four legs over %.1f s" % (
            os.path.join(out_dir, "phases.png"), t.col("time")[-1] - t.col("time")[0]))
    else:
        print("no probing walk: phases.png not drawn (no ctl_phase_* columns, or all -1)")
    if log:
        what = plot_probe_forces(log, metrics, os.path.join(out_dir, "probes.png"))
        print("wrote %s: %d probes (%s)" % (os.path.join(out_dir, "probes.png"), len(log), what))
    else:
        print("no probing log: probes.png not drawn")
    spans = probe_intervals(t) if not missing else []
    if not spans:
        why = ("telemetry has no controller columns (%s ...)" % missing[0]) if missing \
            else "no probe in this run"
        print("no probes: fig7.png and fig8.png not drawn (%s)" % why)
        return 0
    entries = []
    for leg, a, b in spans:
        entries.append(log_entry_for(log, leg, t.col("time")[a], t.col("time")[b]))
    if all_probes:  # every probe, four to a page, in time order
        for page, first in enumerate(range(0, len(spans), 4)):
            chosen = list(range(first, min(first + 4, len(spans))))
            name = "fig7.png" if page == 0 else "fig7-%d.png" % (page + 1)
            plot_fig7(t, spans, entries, chosen, metrics, os.path.join(out_dir, name))
            print("wrote %s: probes %d to %d of %d" % (os.path.join(out_dir, name), chosen[0] + 1,
                                                      chosen[-1] + 1, len(spans)))
    else:
        chosen = choose_probes(spans, entries, 4)
        plot_fig7(t, spans, entries, chosen, metrics, os.path.join(out_dir, "fig7.png"))
        print("wrote %s: %d of %d probes" % (os.path.join(out_dir, "fig7.png"), len(chosen), len(spans)))
    if all(t.has(c) for c in ["ctl_trust_" + leg for leg in LEGS] + ["ctl_f_est_%s_z" % leg for leg in LEGS]):
        what = plot_stance_loads(t, spans, metrics, os.path.join(out_dir, "stance_loads.png"))
        if what:
            print("wrote %s: %s" % (os.path.join(out_dir, "stance_loads.png"), what))
        else:
            print("no trusted stance foot while pressing: stance_loads.png not drawn")
    else:
        print("no ctl_trust_* columns: stance_loads.png not drawn")
    index = min(max(probe_index, 0), len(spans) - 1)
    plot_fig8(t, spans, entries, index, metrics, os.path.join(out_dir, "fig8.png"))
    print("wrote %s: probe %d of %d, %s" % (os.path.join(out_dir, "fig8.png"), index + 1, len(spans),
                                            probe_label(spans[index][0], entries[index],
                                                        t.col("time")[spans[index][1]])))
    return 0


# ---- suite figure ----

def plot_suite(eval_dir, out_dir):
    summary = read_json(os.path.join(eval_dir, "summary.json"))
    scenarios, variants = summary.get("scenarios", []), summary.get("variants", [])
    groups = {(g["scenario"], g["variant"]): g for g in summary.get("groups", [])}
    runs = summary.get("runs", [])
    os.makedirs(out_dir, exist_ok=True)
    fig, (ax_rate, ax_time) = plt.subplots(1, 2, figsize=(max(10, 2.6 * len(scenarios) + 4), 4.8))
    width = 0.8 / max(1, len(variants))
    colours = plt.get_cmap("tab10")
    longest = 0.0
    for v, variant in enumerate(variants):
        xs = np.arange(len(scenarios)) + (v - 0.5 * (len(variants) - 1)) * width
        for s, scenario in enumerate(scenarios):
            g = groups.get((scenario, variant))
            if g is None or not g.get("ran"):
                for ax in (ax_rate, ax_time):
                    ax.axvspan(xs[s] - 0.5 * width, xs[s] + 0.5 * width, facecolor="none",
                               edgecolor="#bbbbbb", hatch="//", linewidth=0.0)
                    ax.text(xs[s], 0.0, "n/a", ha="center", va="bottom", fontsize=7, color="#666666")
                continue
            rate = 100.0 * (g.get("success_rate") or 0.0)
            ax_rate.bar(xs[s], rate, width, color=colours(v))
            ax_rate.text(xs[s], rate, "%d/%d" % (g["successes"], g["ran"]), ha="center", va="bottom",
                         fontsize=7)
            median, worst = g.get("crossing_time_median_s"), g.get("crossing_time_worst_s")
            if median is not None:
                ax_time.bar(xs[s], median, width, color=colours(v), alpha=0.6)
                ax_time.errorbar(xs[s], median, yerr=[[0.0], [worst - median]], color="black",
                                 capsize=3, linewidth=0.8)
                longest = max(longest, worst)
            seeds = [r["crossing_time_s"] for r in runs if r["scenario"] == scenario
                     and r["variant"] == variant and r.get("crossing_time_s") is not None]
            ax_time.plot([xs[s]] * len(seeds), seeds, ".", color="black", markersize=3)
            if median is None:
                ax_time.text(xs[s], 0.0, "none\ncrossed", ha="center", va="bottom", fontsize=7)
    for ax in (ax_rate, ax_time):
        ax.set_xticks(np.arange(len(scenarios)))
        ax.set_xticklabels(scenarios)
        ax.set_xlim(-0.5, len(scenarios) - 0.5)
        ax.set_xlabel("scenario")
        ax.grid(True, axis="y", linewidth=0.3)
    ax_rate.set_ylabel("success rate [%]")
    ax_rate.set_ylim(0, 110)
    ax_rate.set_title("Success rate (goal reached without a fall)")
    ax_time.set_ylabel("crossing time [s]")
    ax_time.set_ylim(0, 1.15 * longest if longest > 0 else 1.0)
    ax_time.set_title("Crossing time of the successful runs\n(bar: median, line: worst, dots: seeds)",
                      fontsize=10)
    handles = [Patch(color=colours(v), label=variant) for v, variant in enumerate(variants)]
    handles.append(Patch(facecolor="none", edgecolor="#999999", hatch="//",
                         label="n/a: variant unavailable in this build"))
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, -0.08), ncol=len(handles),
               fontsize=8)
    fig.suptitle("Suite %s: %d scenarios x %d variants x %d seeds" % (
        summary.get("suite", "?"), len(scenarios), len(variants), summary.get("seeds", 0)))
    fig.tight_layout()
    path = os.path.join(out_dir, "suite.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    ran = sum(1 for r in runs if r.get("status") != "unavailable")
    print("wrote %s: %d scenarios x %d variants, %d runs ran" % (path, len(scenarios), len(variants), ran))
    return 0


def main(argv):
    parser = argparse.ArgumentParser(prog="surefoot_plots.py", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="the figures of one run folder")
    run.add_argument("run_dir")
    run.add_argument("--out", help="folder for the PNG files (default RUN_DIR/plots)")
    run.add_argument("--probe", type=int, default=1, help="the probe Fig. 8 shows, from 1 (default 1)")
    run.add_argument("--all-probes", action="store_true",
                     help="Fig. 7 of every probe (fig7.png, fig7-2.png, ..., four each) instead of "
                          "the first of each verdict")
    suite = sub.add_parser("suite", help="the figure of an eval folder (summary.json)")
    suite.add_argument("eval_dir")
    suite.add_argument("--out", help="folder for the PNG files (default EVAL_DIR/plots)")
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            return plot_run(args.run_dir, args.out or os.path.join(args.run_dir, "plots"), args.probe - 1,
                            args.all_probes)
        return plot_suite(args.eval_dir, args.out or os.path.join(args.eval_dir, "plots"))
    except InputError as error:
        sys.stderr.write("surefoot_plots: %s\n" % error)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
