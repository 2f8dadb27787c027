#!/usr/bin/python3
"""Writes a synthetic run folder of a probing walk, following the telemetry and metrics contract of
the probing walk (the ctl_* columns of telemetry.csv, the "probing" record of metrics.json) and
terrain.json (sim/eval/terrain_json.h), for the plot tests (tests/sim/eval_plot_test.cc):

    eval_synthetic_run.py DIR

Three probes at 50 Hz: FR safe (t 5.0 .. 5.6 s), FL collapsed (9.0 .. 9.3 s), FL's first
alternative safe (12.0 .. 12.6 s); each of the six envelope forces held 100 ms; before each probe
the leg moves (1 s) and descends (0.5 s), after the collapse it is held up (1 s). Standard library
only, so that it runs wherever python3 does.
"""

import json
import math
import os
import sys

LEGS = ["FR", "FL", "RR", "RL"]
RATE_HZ = 50.0
DURATION_S = 15.0
# Nominal feet (x, y) relative to the base, m.
FEET_B = {"FR": (0.24, -0.13), "FL": (0.24, 0.13), "RR": (-0.24, -0.13), "RL": (-0.24, 0.13)}
PROBES = [  # (leg, start s, holds, verdict, attempt, point)
    (0, 5.0, 6, "safe", 0, "centre"),
    (1, 9.0, 3, "collapsed", 0, "centre"),
    (1, 12.0, 6, "safe", 1, "centre"),
]
ENVELOPE = [(-5.0, 2.0, 60.0), (5.0, -2.0, 80.0), (0.0, 4.0, 100.0),
            (-8.0, 0.0, 120.0), (8.0, -4.0, 90.0), (0.0, 0.0, 70.0)]


def phase_of(leg, t):
    """The phase (probing/probing_types.h, LegPhase) of `leg` at `t` outside its probes."""
    for k, start, holds, verdict, attempt, point in PROBES:
        if k != leg:
            continue
        if start - 1.5 <= t < start - 0.5:
            return 4  # move
        if start - 0.5 <= t < start:
            return 5  # detect_contact
        if verdict == "collapsed" and start + 0.1 * holds <= t < start + 0.1 * holds + 1.0:
            return 8  # leg_up
    return 0  # stance


def main(out):
    os.makedirs(out, exist_ok=True)
    names = ["time", "base_x", "base_y", "base_z"]
    for leg in LEGS:
        names += ["foot_%s_%s" % (leg, s) for s in ("fx", "fy", "fz", "px", "py", "pz")]
    names += ["ctl_phase_" + leg for leg in LEGS] + ["ctl_probing_leg"]
    names += ["ctl_f_probe_" + a for a in "xyz"] + ["ctl_f_mpc_" + a for a in "xyz"]
    names += ["ctl_f_est_%s_%s" % (leg, a) for leg in LEGS for a in "xyz"]
    names += ["ctl_env_min_" + a for a in "xyz"] + ["ctl_env_max_" + a for a in "xyz"]
    names += ["ctl_com_x", "ctl_com_y"]
    names += ["ctl_foot_%s_%s" % (leg, a) for leg in LEGS for a in "xyz"]
    names += ["ctl_sp_margin"]
    names += ["ctl_trust_" + leg for leg in LEGS]
    rows = []
    log = []
    for i in range(int(DURATION_S * RATE_HZ)):
        t = i / RATE_HZ
        bx = 0.3 + 0.02 * t
        row = {"time": t, "base_x": bx, "base_y": 0.0, "base_z": 0.45}
        probing = -1
        force = None
        for leg, start, holds, verdict, attempt, point in PROBES:
            if start <= t < start + 0.1 * holds:
                probing = leg
                force = ENVELOPE[min(int((t - start) / 0.1), 5)]
        for k, leg in enumerate(LEGS):
            fx, fy = FEET_B[leg]
            row["foot_%s_px" % leg] = bx + fx
            row["foot_%s_py" % leg] = fy
            row["foot_%s_pz" % leg] = 0.02
            load = 0.0 if k == probing and force is None else 100.0
            row["foot_%s_fx" % leg], row["foot_%s_fy" % leg], row["foot_%s_fz" % leg] = 0.0, 0.0, load
            row["ctl_phase_" + leg] = 6 if k == probing else phase_of(k, t)
            for a, v in zip("xyz", (bx + fx, fy, 0.02)):
                row["ctl_foot_%s_%s" % (leg, a)] = v
        row["ctl_probing_leg"] = probing
        nan = float("nan")
        for a in range(3):
            axis = "xyz"[a]
            commanded = force[a] if force else nan
            row["ctl_f_probe_" + axis] = commanded
            row["ctl_f_mpc_" + axis] = 0.85 * commanded + 1.0 if force else nan
            row["ctl_env_min_" + axis] = min(e[a] for e in ENVELOPE) if force else nan
            row["ctl_env_max_" + axis] = max(e[a] for e in ENVELOPE) if force else nan
            for k, leg in enumerate(LEGS):
                est = (0.8 * commanded + 2.0 * math.sin(7.0 * t)) if k == probing else (
                    100.0 if axis == "z" else 0.0)
                row["ctl_f_est_%s_%s" % (leg, axis)] = est
        row["ctl_com_x"] = bx - 0.02 + 0.01 * math.sin(t)
        row["ctl_com_y"] = 0.03 * (1 if probing == 0 else -1 if probing == 1 else 0)
        row["ctl_sp_margin"] = 0.04 if probing >= 0 else nan
        # Trusted with 80 N (RL: a foothold the walk started on, no limit); stance feet carry 100 N.
        for leg in LEGS:
            row["ctl_trust_" + leg] = nan if leg == "RL" else 80.0
        rows.append(row)
    for leg, start, holds, verdict, attempt, point in PROBES:
        bx = 0.3 + 0.02 * start
        fx, fy = FEET_B[LEGS[leg]]
        log.append({"t_s": start, "leg": leg, "attempt": attempt, "point": point,
                    "p_WF": [bx + fx + 0.075 * attempt, fy, 0.0],
                    "envelope_W": [list(e) for e in ENVELOPE],
                    "applied_W": [[0.8 * c for c in e] for e in ENVELOPE],
                    "displacement_m": 0.05 if verdict == "collapsed" else 0.004, "verdict": verdict})
    with open(os.path.join(out, "telemetry.csv"), "w") as f:
        f.write(",".join(names) + "\n")
        for row in rows:
            f.write(",".join("nan" if isinstance(row[n], float) and math.isnan(row[n]) else repr(row[n])
                             for n in names) + "\n")
    metrics = {"scenario": "synthetic", "seed": 1, "controller": "daemon", "variant": "probe-blind",
               "outcome": "time_out", "time_s": DURATION_S, "distance_m": 0.3, "falls": 0,
               "fall_time_s": None, "trapped_feet": [], "real_time_factor": 2.0,
               "probing": {"walk": "probing", "probes": len(log), "strides": 2,
                           "stop_reason": "none", "probing_time_s": 1.5, "walking_time_s": 15.0, "collapses_detected": 1, "alternatives_used": 1,
                           "probe_around_failures": 0, "return_safe": 0, "probing_time_share": 0.1,
                           "log": log}}
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=1)
    identity = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    terrain = {"scenario": "synthetic", "seed": 1,
               "boxes": [{"kind": "static", "centre": [0.5, 0.0, 0.06], "size": [1.0, 0.8, 0.12],
                          "R_WG": identity},
                         {"kind": "plank", "centre": [1.125, -0.1, 0.111], "size": [0.25, 0.2, 0.018],
                          "R_WG": identity}],
               "spheres": [{"kind": "rock", "centre": [1.5, 0.2, 0.04], "radius": 0.04}]}
    with open(os.path.join(out, "terrain.json"), "w") as f:
        json.dump(terrain, f, indent=1)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write("usage: eval_synthetic_run.py DIR\n")
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
