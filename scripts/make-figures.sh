#!/usr/bin/env bash
# Regenerates the README's figures in docs/figures/ with one command: the first 70 simulated
# seconds of the plank field with the probing walk (its path over the terrain, the paper's
# Figs. 7 and 8, each leg's phases, the probing log's forces and displacements: the first probes,
# on the deck before the field; a crossing takes about 1300 s, config/suites/planks_crossing.yaml)
# and the small suite config/suites/figures.yaml (success rate and crossing time per scenario and
# variant).
# Builds first if needed (scripts/bootstrap.sh). Where this build cannot run the probing walk,
# the run is the MPC-only baseline and says so (Figs. 7 and 8 then have nothing to show).
# Work files go to out/figures/; extra arguments go to `surefoot-sim eval` (e.g. --jobs 1).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$("$root/scripts/bootstrap.sh" | tail -n 1)
sim="$build/sim/surefoot-sim"
work="$root/out/figures"
figures="$root/docs/figures"
cd "$root"
rm -rf "$work"
mkdir -p "$work" "$figures"

variant=probe-blind
set +e
"$sim" run config/scenarios/planks.yaml --seed 1 --duration 70 --variant "$variant" --quiet --out "$work/run"
status=$?
set -e
if [ "$status" -eq 3 ]; then
  echo "make-figures: the probing walk is unavailable in this build; the run is the baseline" >&2
  variant=baseline
  "$sim" run config/scenarios/planks.yaml --seed 1 --duration 70 --variant "$variant" --quiet --out "$work/run"
elif [ "$status" -ne 0 ]; then
  exit "$status"
fi
"$sim" plot "$work/run" --out "$work/run/plots"
rm -f "$figures"/planks_*.png
for png in "$work/run/plots"/*.png; do
  cp "$png" "$figures/planks_${variant}_$(basename "$png")"
done

"$sim" eval config/suites/figures.yaml --out "$work/suite" "$@"
cp "$work/suite/plots/suite.png" "$figures/suite_figures.png"
cp "$work/suite/summary.md" "$figures/suite_figures.md"
echo "make-figures: wrote $(ls "$figures" | tr '\n' ' ')"
