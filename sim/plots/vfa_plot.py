#!/usr/bin/python3
"""Draws the Visual Foothold Adaptation as the paper's Fig. 3 and Fig. 9 show it.

Input: the JSON of `surefoot-sim vfa SCENARIO --at X,Y` (sim/vfa_command.h). Output: one PNG
with two panels, axes in metres in the map's frame:
  (a) the elevation map around the robot (height as colour), each leg's foothold height map as
      white (safe) and black (unsafe) dots, its safe polygon (orange, blue, yellow, purple for
      FR, FL, RR, RL, as in the paper), the reference foothold (x) and the chosen one (square);
  (b) one leg's foothold height map close up: each cell coloured by its height with a marker
      for its verdict (safe, or the first criterion it failed), the polygon, the reference and
      the chosen foothold.

Usage: /usr/bin/python3 sim/plots/vfa_plot.py FILE.json [--leg FR|FL|RR|RL] [--out FILE.png]
(--leg: the panel (b) leg; default the one moved farthest by the adaptation.)
"""

import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

LEG_COLOURS = {"FR": "tab:orange", "FL": "tab:blue", "RR": "gold", "RL": "tab:purple"}
VERDICT_MARKERS = {
    "safe": ("o", "white"),
    "missing": ("x", "grey"),
    "uncertain": ("+", "grey"),
    "edge": ("s", "black"),
    "rough": ("D", "black"),
    "steep": ("^", "black"),
    "unreachable": ("v", "black"),
    "leg_collision": ("<", "black"),
    "swing_collision": (">", "black"),
}


def to_array(rows):
    return np.array([[math.nan if v is None else v for v in row] for row in rows], dtype=float)


def cell_centres(f):
    n = f["window"]
    xs = f["x0"] + f["resolution"] * np.arange(n)
    ys = f["y0"] + f["resolution"] * np.arange(n)
    return xs, ys


def draw_polygon(ax, f, colour, width=2.0):
    if not f["has_region"]:
        return
    vertices = [(v[0], v[1]) for v in f["region"]["vertices_W"]]
    ax.add_patch(Polygon(vertices, closed=True, fill=False, edgecolor=colour, linewidth=width))


def draw_feet(ax, f, colour, size=60):
    ax.scatter([f["p_ref_W"][0]], [f["p_ref_W"][1]], marker="x", s=size, c=colour, zorder=5,
               linewidths=2)
    ax.scatter([f["p_W"][0]], [f["p_W"][1]], marker="s", s=size, facecolors="none",
               edgecolors=colour, zorder=5, linewidths=2)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json")
    parser.add_argument("--leg", choices=list(LEG_COLOURS))
    parser.add_argument("--out")
    args = parser.parse_args(argv)
    with open(args.json) as stream:
        data = json.load(stream)
    out = args.out or args.json.rsplit(".", 1)[0] + ".png"
    footholds = data["footholds"]
    if not footholds:
        sys.exit("vfa_plot: no footholds in " + args.json)

    def moved(f):
        return math.hypot(f["p_W"][0] - f["p_ref_W"][0], f["p_W"][1] - f["p_ref_W"][1])

    focus = (next(f for f in footholds if f["leg"] == args.leg) if args.leg
             else max(footholds, key=moved))

    m = data["map"]
    heights = to_array(m["heights"])  # [i along x][j along y]
    res = m["resolution"]
    extent = [m["x0"] - res / 2, m["x0"] + res * (m["rows"] - 0.5),
              m["y0"] - res / 2, m["y0"] + res * (m["cols"] - 0.5)]
    known = heights[np.isfinite(heights)]
    vmin, vmax = (float(known.min()), float(known.max())) if known.size else (0.0, 1.0)

    fig, (ax_map, ax_zoom) = plt.subplots(1, 2, figsize=(13, 6), gridspec_kw={"width_ratios": [1.25, 1]})
    image = ax_map.imshow(heights.T, origin="lower", extent=extent, cmap="viridis", vmin=vmin,
                          vmax=vmax, interpolation="nearest")
    fig.colorbar(image, ax=ax_map, label="terrain height z (m)", shrink=0.85)
    lo_x, hi_x, lo_y, hi_y = math.inf, -math.inf, math.inf, -math.inf
    for f in footholds:
        if f["window"] == 0:
            draw_feet(ax_map, f, LEG_COLOURS[f["leg"]])
            continue
        xs, ys = cell_centres(f)
        verdicts = np.array(f["verdicts"])
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        safe = verdicts == "safe"
        ax_map.scatter(gx[safe], gy[safe], s=6, c="white", edgecolors="none")
        ax_map.scatter(gx[~safe], gy[~safe], s=6, c="black", edgecolors="none")
        draw_polygon(ax_map, f, LEG_COLOURS[f["leg"]])
        draw_feet(ax_map, f, LEG_COLOURS[f["leg"]])
        lo_x, hi_x = min(lo_x, xs[0]), max(hi_x, xs[-1])
        lo_y, hi_y = min(lo_y, ys[0]), max(hi_y, ys[-1])
    if math.isfinite(lo_x):
        margin = 0.15
        ax_map.set_xlim(lo_x - margin, hi_x + margin)
        ax_map.set_ylim(lo_y - margin, hi_y + margin)
    ax_map.set_aspect("equal")
    ax_map.set_xlabel("x (m)")
    ax_map.set_ylabel("y (m)")
    for leg, colour in LEG_COLOURS.items():
        ax_map.plot([], [], color=colour, linewidth=2, label=leg + " safe polygon")
    ax_map.scatter([], [], marker="o", s=12, c="white", edgecolors="black", linewidths=0.5,
                   label="safe cell")
    ax_map.scatter([], [], marker="o", s=12, c="black", label="unsafe cell")
    ax_map.legend(loc="lower left", fontsize=7, framealpha=0.85)
    ax_map.set_title("(a) %s, seed %d: the four foothold height maps" % (data["scenario"], data["seed"]),
                     fontsize=9)

    # (b) the focus leg's window.
    colour = LEG_COLOURS[focus["leg"]]
    if focus["window"] > 0:
        xs, ys = cell_centres(focus)
        fh = to_array(focus["heights"])
        r = focus["resolution"]
        ax_zoom.imshow(fh.T, origin="lower", cmap="viridis", vmin=vmin, vmax=vmax,
                       extent=[xs[0] - r / 2, xs[-1] + r / 2, ys[0] - r / 2, ys[-1] + r / 2],
                       interpolation="nearest")
        verdicts = np.array(focus["verdicts"])
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        for verdict, (marker, face) in VERDICT_MARKERS.items():
            mask = verdicts == verdict
            if mask.any():
                ax_zoom.scatter(gx[mask], gy[mask], marker=marker, s=40, c=face,
                                edgecolors="black" if face == "white" else None,
                                linewidths=0.6, label="%s (%d)" % (verdict, int(mask.sum())))
        draw_polygon(ax_zoom, focus, colour, width=2.5)
    draw_feet(ax_zoom, focus, colour, size=120)
    ax_zoom.scatter([], [], marker="x", c="k", label="reference foothold")
    ax_zoom.scatter([], [], marker="s", facecolors="none", edgecolors="k", label="chosen foothold")
    ax_zoom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax_zoom.set_aspect("equal")
    ax_zoom.set_xlabel("x (m)")
    ax_zoom.set_ylabel("y (m)")
    ax_zoom.set_title("(b) leg %s: %s, %d of %d cells safe, moved %.3f m"
                      % (focus["leg"], focus["status"], focus["safe_cells"],
                         focus["window"] ** 2, moved(focus)), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print("vfa_plot: wrote " + out)


if __name__ == "__main__":
    main(sys.argv[1:])
