#!/usr/bin/env bash
# The README's main-job command: set-up on a fresh Debian 12 machine, build, then the main job.
# Extra arguments go to the program that runs it.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$("$root/scripts/bootstrap.sh" | tail -n 1)
export CYCLONEDDS_URI="file://$root/config/dds/cyclonedds-loopback.xml"
cd "$root"
if [ -x "$build/sim/surefoot-sim" ]; then
  exec "$build/sim/surefoot-sim" run config/scenarios/planks.yaml --seed 1 --out "$root/out/demo" "$@"
fi
exec "$build/model/surefoot-model" config/aliengo.urdf "$@"
