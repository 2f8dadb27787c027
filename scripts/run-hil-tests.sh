#!/usr/bin/env bash
# Runs the SocketCAN (hardware-in-the-loop) tests, CTest label `hil`, of a build tree:
#   scripts/run-hil-tests.sh BUILD_DIR [CTEST_ARG...]
# 1. where vcan0 exists (or can be created: `ip link add dev vcan0 type vcan`), directly;
# 2. else inside a small VM with a Debian kernel that has vcan (scripts/vcan-vm.sh);
# 3. else it prints why neither is possible and exits 0, or 1 when SUREFOOT_REQUIRE_VCAN=1.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [CTEST_ARG...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
shift
ctest_cmd=(ctest --output-on-failure --no-tests=error -L hil "$@")

unavailable() {
  echo "run-hil-tests: the SocketCAN tests cannot run here: $*" >&2
  if [ "${SUREFOOT_REQUIRE_VCAN:-0}" = 1 ]; then
    echo "run-hil-tests: SUREFOOT_REQUIRE_VCAN=1, so this is a failure" >&2
    exit 1
  fi
  exit 0
}

native_vcan() {
  [ -e /sys/class/net/vcan0 ] && return 0
  command -v ip >/dev/null || return 1
  ip link add dev vcan0 type vcan 2>/dev/null || { modprobe vcan 2>/dev/null && ip link add dev vcan0 type vcan 2>/dev/null; } || return 1
  # Extra buses for the multi-bus tests; the tests that need them say so when they are absent.
  for n in 1 2 3; do ip link add dev "vcan$n" type vcan 2>/dev/null || true; done
  return 0
}

if native_vcan; then
  for n in 0 1 2 3; do
    [ -e "/sys/class/net/vcan$n" ] && ip link set "vcan$n" up 2>/dev/null || true
  done
  echo "run-hil-tests: vcan0 is available here: running the hil tests directly" >&2
  cd "$build"
  exec "${ctest_cmd[@]}"
fi

echo "run-hil-tests: no vcan on this kernel: running the hil tests in a VM (scripts/vcan-vm.sh)" >&2
status=0
"$root/scripts/vcan-vm.sh" "$build" "${ctest_cmd[@]}" || status=$?
if [ "$status" -eq 77 ]; then
  unavailable "no vcan0 on this kernel, and no VM could be prepared (see above)"
fi
exit "$status"
