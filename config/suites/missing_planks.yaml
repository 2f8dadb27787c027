# The paper's missing-planks experiment at full length (Medeiros et al., RA-L 2025, Sec. III,
# Fig. 9): the probing walk with the elevation map and Visual Foothold Adaptation (probe-map)
# against the same walk blind (probe-blind, whose probes into holes end in over-extension and an
# alternative) and the MPC-only baseline, each crossing config/scenarios/planks_missing.yaml,
# seeds 1..10. Not part of the default tests: run it with
# `surefoot-sim eval config/suites/missing_planks.yaml` (README, Evaluation). Keys as documented
# in config/suites/smoke.yaml.
#
# Duration: as config/suites/planks_crossing.yaml, from the probing walk's pace alone (about
# 1000-1060 s for the 2.3 m from the start to the goal on the tilting-plank field); 2000 s leave
# room for the alternatives that holes ask for. Not chosen from any result of this suite.

name: missing_planks
seeds: 10                    # seeds 1..10 (surefoot-sim eval --seeds N widens)
variants: [probe-map, probe-blind, baseline]
scenarios:
  - file: ../scenarios/planks_missing.yaml  # 2.3 m to the goal over a field with planks missing
    name: planks_missing
    duration: 2000
