#!/usr/bin/env bash
# surefoot-sim's help end to end: usage $0 <surefoot-sim> (run from the repository root).
# `run --help` and `emulate --help` print their usage on stdout and exit 0, whatever else is on
# the line; an unknown option exits 2 with the usage on stderr.
set -u
program=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for args in "run --help" "run -h" "run config/scenarios/flat.yaml --help" "--help"; do
  # shellcheck disable=SC2086
  "$program" $args >"$tmp/out" 2>"$tmp/err"; status=$?
  [ $status -eq 0 ] || fail "$args: exit $status, stderr: $(cat "$tmp/err")"
  grep -q "usage: surefoot-sim run SCENARIO" "$tmp/out" || fail "$args: no usage on stdout"
  grep -q "the scenario's walk" "$tmp/out" || fail "$args: the daemon controller's walk is not described"
  ! grep -q "then hold" "$tmp/out" || fail "$args: still says 'then hold'"
  [ ! -s "$tmp/err" ] || fail "$args: wrote to stderr: $(cat "$tmp/err")"
done

"$program" emulate --help >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 0 ] || fail "emulate --help: exit $status, stderr: $(cat "$tmp/err")"
grep -q "usage: surefoot-sim emulate --can" "$tmp/out" || fail "emulate --help: no usage on stdout"

for args in "eval --help" "eval config/suites/smoke.yaml --help"; do
  # shellcheck disable=SC2086
  "$program" $args >"$tmp/out" 2>"$tmp/err"; status=$?
  [ $status -eq 0 ] || fail "$args: exit $status, stderr: $(cat "$tmp/err")"
  grep -q "usage: surefoot-sim eval SUITE" "$tmp/out" || fail "$args: no usage on stdout"
done
"$program" plot --help >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 0 ] || fail "plot --help: exit $status, stderr: $(cat "$tmp/err")"
grep -q "usage: surefoot-sim plot RUN_DIR" "$tmp/out" || fail "plot --help: no usage on stdout"

"$program" run config/scenarios/flat.yaml --bogus >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 2 ] || fail "unknown option: exit $status, expected 2"
grep -q "unknown option --bogus" "$tmp/err" || fail "unknown option: message was: $(cat "$tmp/err")"
echo "surefoot-sim's help behaves"
