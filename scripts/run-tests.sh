#!/usr/bin/env bash
# The README's test command: set-up on a fresh Debian 12 machine, build, then the whole default
# test suite (unit and integration tests through CTest; the SocketCAN tests over vcan, inside a
# small VM where this kernel has no CAN). Extra arguments go to ctest (e.g. -L model).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$("$root/scripts/bootstrap.sh" | tail -n 1)
# DDS never leaves loopback on these machines: every test uses the project's own config.
export CYCLONEDDS_URI="file://$root/config/dds/cyclonedds-loopback.xml"
cd "$build"
status=0
ctest --output-on-failure --no-tests=error -j "${SUREFOOT_TEST_JOBS:-2}" -LE hil "$@" || status=$?
if [ $# -eq 0 ] && [ -x "$root/scripts/run-hil-tests.sh" ]; then
  "$root/scripts/run-hil-tests.sh" "$build" || status=$?
fi
exit $status
