#!/usr/bin/env bash
# surefoot-model end to end: usage $0 <surefoot-model> (run from the repository root).
# The real URDF prints its model (exit 0); a malformed one is refused on stderr (exit 1); a usage
# error exits 2.
set -u
program=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$program" config/aliengo.urdf >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 0 ] || fail "real URDF: exit $status, stderr: $(cat "$tmp/err")"
grep -q "total mass: 24.937 kg" "$tmp/out" || fail "real URDF: no 'total mass: 24.937 kg' in: $(cat "$tmp/out")"
grep -q "standing height (trunk origin above ground): 0.424" "$tmp/out" || fail "real URDF: no standing height 0.424"
grep -q "merged: FR_foot" "$tmp/out" || fail "real URDF: the merged foot is not listed"

head -c 2000 config/aliengo.urdf >"$tmp/truncated.urdf"
"$program" "$tmp/truncated.urdf" >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 1 ] || fail "malformed URDF: exit $status, expected 1"
grep -q "truncated.urdf: malformed URDF" "$tmp/err" || fail "malformed URDF: message was: $(cat "$tmp/err")"

"$program" >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 2 ] || fail "no argument: exit $status, expected 2"
grep -q "usage: surefoot-model" "$tmp/err" || fail "no argument: no usage on stderr"

"$program" --help >"$tmp/out" 2>"$tmp/err"; status=$?
[ $status -eq 0 ] || fail "--help: exit $status"
grep -q "Exit status" "$tmp/out" || fail "--help: no usage on stdout"
echo "surefoot-model behaves"
