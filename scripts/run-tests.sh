#!/usr/bin/env bash
# The README's test command: set-up on a fresh Debian 12 machine, build, then the whole default
# test suite: unit and integration tests through CTest, then the SocketCAN (hil) tests over vcan,
# natively where the kernel has vcan, else inside a small VM (scripts/run-hil-tests.sh).
# Extra arguments go to ctest (e.g. -L model) and skip the hil run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$("$root/scripts/bootstrap.sh" | tail -n 1)
# DDS never leaves loopback on these machines: every test uses the project's own config.
export CYCLONEDDS_URI="file://$root/config/dds/cyclonedds-loopback.xml"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cd "$build"
status=0
ctest --output-on-failure --no-tests=error -j "${SUREFOOT_TEST_JOBS:-2}" -LE hil "$@" 2>&1 | tee -a "$log" || status=$?
if [ $# -eq 0 ]; then
  "$root/scripts/run-hil-tests.sh" "$build" 2>&1 | tee -a "$log" || status=$?
fi
# One closing line over both runs: "N passed, N failed".
read -r passed failed < <(sed -E 's/\x1b\[[0-9;]*m//g' "$log" |
  sed -nE 's/.*[0-9]+% tests passed, ([0-9]+) tests? failed out of ([0-9]+).*/\1 \2/p' |
  awk '{f += $1; t += $2} END {print t - f, f + 0}')
echo "surefoot tests: ${passed} passed, ${failed} failed"
exit $status
