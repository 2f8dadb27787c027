#!/usr/bin/env bash
# scripts/check-includes.sh against small trees made here: allowed includes pass (probing/ and
# terrain/ included, before those folders exist), and each kind of forbidden one fails with its
# file, line and rule. Usage: $0 <check-includes.sh>
set -u
check=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
put() { mkdir -p "$(dirname "$tmp/$1")"; printf '%b' "$2" >"$tmp/$1"; }  # FILE TEXT
reset() { rm -rf "${tmp:?}"/*; }

# Allowed: each layer on the ones below it, the adapters and programs above their folder.
reset
put model/a.h '#pragma once\n#include "config/yaml_reader.h"\n#include <Eigen/Core>\n'
put terrain/vfa.h '#include "model/robot_model.h"\n#include "estimation/estimator.h"\n'
put mpc/ocp/x.h '#include "terrain/vfa.h"\n'
put probing/machine.h '#include "wbc/whole_body_controller.h"\n#include "terrain/vfa.h"\n#include "mpc/to/stride_optimizer.h"\n'
put daemon/x.cc '#include "probing/machine.h"\n#include "idl/dds_entities.h"\n#include <dds/dds.h>\n'
put daemon/surefootd_main.cc '#include "sim/simulation.h"\n'
put sim/daemon_controller.h '#include "daemon/rt_cycle.h"\n#include <ode/ode.h>\n'
put tests/x.cc '#include "sim/world.h"\n#include "daemon/daemon.h"\n'
"$check" "$tmp" >"$tmp.out" 2>&1 || fail "an allowed tree was refused: $(cat "$tmp.out")"

# Forbidden, one tree each (FILE|LINE|TEXT|what the check must say): the message names the file,
# the line and the include; a folder without a rule fails as a whole.
while IFS='|' read -r file line text message; do
  reset
  put "$file" "$text"
  "$check" "$tmp" >"$tmp.out" 2>&1; status=$?
  [ $status -eq 1 ] || fail "$file: exit $status, expected 1: $(cat "$tmp.out")"
  grep -qF "$file$line: $message" "$tmp.out" || fail "$file: no '$file$line: $message' in: $(cat "$tmp.out")"
done <<'CASES'
wbc/x.h|:2|#pragma once\n#include "sim/controller.h"\n|wbc/ may not include "sim/controller.h"
wbc/x.h|:1|#include "daemon/stand_up_controller.h"\n|wbc/ may not include "daemon/stand_up_controller.h"
hal/x.h|:1|#include "sim/world.h"\n|hal/ may not include "sim/world.h"
hal/can/x.cc|:2|\n#include <dds/dds.h>\n|hal/ may not include <dds/dds.h>
model/x.cc|:1|#include "estimation/estimator.h"\n|model/ may not include "estimation/estimator.h"
terrain/x.h|:1|#include "mpc/ocp/plan.h"\n|terrain/ may not include "mpc/ocp/plan.h"
probing/x.h|:1|#include "daemon/locomotion.h"\n|probing/ may not include "daemon/locomotion.h"
mpc/walk/x.cc|:1|#include "probing/machine.h"\n|mpc/ may not include "probing/machine.h"
mpc/x.cc|:1|#include <ode/ode.h>\n|mpc/ may not include <ode/ode.h>
sim/world.h|:1|#include "daemon/daemon.h"\n|sim/ may not include "daemon/daemon.h"
wbc/x.cc|:1|#include "tests/testing/counting_new.h"\n|wbc/ may not include "tests/testing/counting_new.h"
planner/x.cc||#include "mpc/ocp/plan.h"\n|folder planner/ has no include rule
CASES
rm -f "$tmp.out"
echo "the include rule check refuses every forbidden include and passes the allowed ones"
