#!/bin/sh
# The systemd files install with `cmake --install` and hang together: the unit is Type=notify
# with a watchdog, its EnvironmentFile, ExecStartPre script and DDS config are the installed
# ones, and the CAN bring-up script does nothing without SUREFOOT_HAL=can and refuses an
# interface that does not exist.
#   systemd_install_test.sh BUILD_DIR
set -eu
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --component systemd --prefix "$prefix" >/dev/null
unit=$prefix/lib/systemd/system/surefootd.service
env=$prefix/etc/surefoot/surefootd.env
script=$prefix/libexec/surefoot/surefoot-can-up
for file in "$unit" "$env" "$script" "$prefix/lib/sysusers.d/surefoot.conf" \
            "$prefix/share/surefoot/dds/cyclonedds-loopback.xml"; do
  [ -f "$file" ] || fail "not installed: $file"
done
[ -x "$script" ] || fail "not executable: $script"

# The paths are the ones configured at build time (the build's prefix, not the test's).
installed_prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
grep -qE '@[A-Z_]+@' "$unit" "$env" && fail "unsubstituted @VARIABLE@ left"
for line in "Type=notify" "WatchdogSec=" "Restart=on-failure" "LimitRTPRIO=" "LimitMEMLOCK=" \
            "User=surefoot" "EnvironmentFile=" "ExecStartPre=+" "ExecStart="; do
  grep -q "^$line" "$unit" || fail "$unit has no line $line"
done
env_file=$(sed -n 's/^EnvironmentFile=//p' "$unit")
case $env_file in "$installed_prefix"/*|/etc/*) ;; *) fail "EnvironmentFile=$env_file" ;; esac
grep -q "^CYCLONEDDS_URI=file://.*/share/surefoot/dds/cyclonedds-loopback.xml$" "$env" ||
  fail "CYCLONEDDS_URI does not point to the installed loopback config"
grep -q "^SUREFOOT_CAN_BITRATE=1000000$" "$env" || fail "bitrate is not 1 Mbit/s"

# systemd's own parser, where it is installed: only the programs (installed under the build's
# prefix, not this test's) may be missing.
if command -v systemd-analyze >/dev/null 2>&1; then
  problems=$(systemd-analyze verify "$unit" 2>&1 | grep -v "is not executable: No such file" || true)
  [ -z "$problems" ] || fail "systemd-analyze verify: $problems"
fi

# Hardened (an exposure below 3.0 by systemd's own rating), with real-time scheduling and memory
# locking kept: the capabilities, the limits, and no RestrictRealtime.
for line in "AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK" "RestrictRealtime=no" \
            "LimitRTPRIO=95" "LimitMEMLOCK=infinity" "ProtectSystem=strict" "UMask=0027"; do
  grep -q "^$line$" "$unit" || fail "$unit has no line $line"
done
if command -v systemd-analyze >/dev/null 2>&1 &&
   systemd-analyze security --help 2>/dev/null | grep -q -- "--offline"; then
  rating=$(systemd-analyze security --offline=yes "$unit" 2>&1 |
           sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
  [ -n "$rating" ] || fail "systemd-analyze security gave no rating"
  awk -v r="$rating" 'BEGIN { exit !(r < 3.0) }' || fail "exposure $rating, not below 3.0"
  echo "systemd-analyze security: exposure $rating"
fi

out=$(SUREFOOT_HAL=sim "$script") || fail "bring-up with SUREFOOT_HAL=sim failed"
[ "$out" = "surefoot-can-up: SUREFOOT_HAL=sim: no CAN bring-up" ] || fail "sim: $out"
if err=$(SUREFOOT_HAL=can SUREFOOT_CAN_INTERFACES=sfnone0 "$script" 2>&1); then
  fail "bring-up of a missing interface succeeded"
fi
case $err in *"no interface sfnone0"*) ;; *) fail "missing interface: $err" ;; esac
echo "systemd files install and check out under $prefix"
