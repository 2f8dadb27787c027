# The smoke suite: the default tests run it (tests/sim/eval_command_test.cc) to prove that
# `surefoot-sim eval` runs a matrix, keeps each run's folder and summarises it. Runs are cut
# short (15 s: the stand-up and 12 s of the walk), so their outcomes say nothing about the
# controller; config/suites/paper.yaml is the evaluation. Read by sim/eval/suite.h: every key is
# checked, unknown keys are refused with file, line, key, value and the allowed range.

name: smoke                  # the summary's title and the default output folder out/eval/<name>
                             # (letters, digits, '_', '-', '.')
seeds: 2                     # seeds first_seed .. first_seed + seeds - 1 of every scenario
                             # (surefoot-sim eval --seeds N overrides). [1, 10000]
first_seed: 1                # optional, default 1. [0, 1e9]
variants: [probe-blind, probe-map, baseline]  # the controller variants, in the summary's order:
                             # probe-blind, probe-map (the probing walk without and with the
                             # elevation map), baseline (the MPC-only crawl); each once
scenarios:                   # each: file (relative to this file, or absolute: any scenario file
                             # with a walk), optional name (default the scenario's; unique, used
                             # for run folders) and duration (s simulated at most, default the
                             # scenario's; after its walk start, (0, 86400])
  - file: ../scenarios/planks.yaml
    duration: 15
  - file: ../scenarios/flat.yaml
    duration: 15
