#!/usr/bin/env python3
"""Where the probing walk's probes touched down, by ground truth, for every run of an eval suite.

Usage: scripts/probe-touchdown-heights.py SUITE_OUT_DIR [--hole-below Z]

For each probing run in SUITE_OUT_DIR/runs/<scenario>/<variant>/seed-<n>/ (baseline runs have no
probes), every touch-down that started a probe (a leg's phase going from DETECT_CONTACT to PROBE
in telemetry.csv: probing/probing_types.h, LegPhase 5 -> 6) and the true foot centre height then
(the simulator's foot_<leg>_pz). A foot centre below Z (default 0.08 m) stands in a hole: on the
plank fields the ground under the planks is z = 0 and the plank tops z = 0.12, so foot centres
(radius 0.0265 m) read about 0.026 m and 0.146 m. Also counts the probes that ended without contact
(DETECT_CONTACT -> LEG_UP: over-extension). The README's missing-planks table comes from it.
The telemetry's rate (50 Hz by default) is far above a phase's length (0.5 s and more).
"""
import argparse
import csv
import json
import pathlib

LEGS = ["FR", "FL", "RR", "RL"]
DETECT_CONTACT, PROBE, LEG_UP = 5, 6, 8


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("suite_dir", type=pathlib.Path)
    parser.add_argument("--hole-below", type=float, default=0.08, help="m, foot centre height")
    args = parser.parse_args()
    for run in sorted(args.suite_dir.glob("runs/*/*/seed-*")):
        if run.parent.name == "baseline" or not (run / "metrics.json").exists():
            continue
        metrics = json.loads((run / "metrics.json").read_text())
        with open(run / "telemetry.csv", newline="") as f:
            rows = csv.reader(f)
            header = next(rows)
            col = {name: i for i, name in enumerate(header)}
            previous = None
            touchdowns, in_hole, no_contact = 0, [], 0
            for row in rows:
                phases = [int(float(row[col["ctl_phase_" + leg]])) for leg in LEGS]
                if previous is not None:
                    for i, leg in enumerate(LEGS):
                        if previous[i] == DETECT_CONTACT and phases[i] == PROBE:
                            touchdowns += 1
                            z = float(row[col["foot_%s_pz" % leg]])
                            if z < args.hole_below:
                                in_hole.append("%s at %.1f s (z %.3f m)" % (leg, float(row[0]), z))
                        if previous[i] == DETECT_CONTACT and phases[i] == LEG_UP:
                            no_contact += 1
                previous = phases
        name = "/".join(run.parts[-3:])
        print("%s: %s; %d probe touch-downs, %d in a hole%s; %d without contact" %
              (name, metrics["outcome"], touchdowns, len(in_hole),
               (" (" + ", ".join(in_hole) + ")") if in_hole else "", no_contact))


if __name__ == "__main__":
    main()
