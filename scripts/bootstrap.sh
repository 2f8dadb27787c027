#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Surefoot and builds it:
#   1. apt-get installs whatever of scripts/debian-packages.txt is missing (needs root);
#   2. configures with the CMake preset in SUREFOOT_PRESET (default: release; ci when CI=true);
#   3. builds everything.
# Prints the build directory on its last line. Safe to run again: it only does what is missing.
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
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cd "$root"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs" 2>&1 | grep -vE '^\[ *[0-9]+%\] (Building|Linking|Built)' || true
# grep above only thins the log; the build's own status decides.
cmake --build --preset "$preset" -j "$jobs" >/dev/null
echo "$root/build/$preset"
