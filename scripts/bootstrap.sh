#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Surefoot and builds it:
#   1. apt-get installs whatever of scripts/debian-packages.txt is missing (needs root);
#   2. configures with the CMake preset in SUREFOOT_PRESET (default: release; ci when CI=true);
#   3. builds everything.
# Prints the build directory on its last line (stdout); the build's log and each step's wall time
# go to stderr (scripts/fresh-machine-check.sh quotes the times). Safe to run again: it only does
# what is missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${SUREFOOT_PRESET:-$([ "${CI:-}" = true ] && echo ci || echo release)}
jobs=${SUREFOOT_JOBS:-$(nproc)}

mapfile -t wanted < <(grep -vE '^\s*(#|$)' "$root/scripts/debian-packages.txt")
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "bootstrap: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  start=$SECONDS
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "bootstrap: installed ${#missing[@]} packages in $((SECONDS - start)) s" >&2
fi

cd "$root"
start=$SECONDS
if ! cmake --preset "$preset" >/dev/null; then
  echo "bootstrap: the build (preset $preset) failed after $((SECONDS - start)) s: CMake's configure step" >&2
  exit 1
fi
# The log, thinned of progress lines, to stderr: the two commands keep only the last line of stdout,
# and a failing build must still show why. The build's own status decides.
set +e
cmake --build --preset "$preset" -j "$jobs" 2>&1 | grep -vE '^\[ *[0-9]+%\] (Building|Linking|Built)' >&2
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "bootstrap: the build (preset $preset) failed after $((SECONDS - start)) s" >&2
  exit "$status"
fi
echo "bootstrap: configured and built (preset $preset) in $((SECONDS - start)) s" >&2
echo "$root/build/$preset"
