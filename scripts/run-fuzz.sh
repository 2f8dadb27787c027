#!/bin/sh
# Long fuzzing runs, on their own command (the default tests run each target for a bounded number
# of seeded inputs). Builds the fuzz targets with clang against libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer in build/fuzz, then runs each for SECONDS (default 300) from its
# seeds; findings land in build/fuzz/findings/TARGET/.
#   scripts/run-fuzz.sh [SECONDS] [TARGET...]
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-300}
[ $# -gt 0 ] && shift
command -v clang++ >/dev/null || { echo "run-fuzz: needs clang (apt-get install clang)" >&2; exit 2; }
build=build/fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSUREFOOT_LIBFUZZER=ON -DSUREFOOT_SANITIZE=ON -DSUREFOOT_BUILD_BENCH=OFF >/dev/null
targets=${*:-"fuzz_yaml_config fuzz_scenario fuzz_urdf fuzz_can_frame fuzz_dds_command"}
nice cmake --build "$build" -j2 --target $targets
seeds() {
  case $1 in
    fuzz_yaml_config) echo config ;;
    fuzz_scenario) echo config/scenarios ;;
    fuzz_urdf) echo config ;;
    fuzz_can_frame) echo fuzz/seeds/can_frame ;;
    fuzz_dds_command) echo fuzz/seeds/dds_command ;;
  esac
}
status=0
for target in $targets; do
  corpus=$build/corpus/$target findings=$build/findings/$target
  mkdir -p "$corpus" "$findings"
  echo "== $target for $seconds s"
  "$build/fuzz/$target" -max_total_time="$seconds" -artifact_prefix="$findings/" \
    -timeout=10 -rss_limit_mb=2048 "$corpus" $(seeds "$target") || status=1
done
exit $status
