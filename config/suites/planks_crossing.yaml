# The paper's central comparison at full length (Medeiros et al., RA-L 2025, Sec. III, Fig. 6):
# the probing walk without the elevation map against the MPC-only baseline, each crossing the
# tilting-plank field of config/scenarios/planks.yaml, seeds 1..10. Not part of the default
# tests: run it with `surefoot-sim eval config/suites/planks_crossing.yaml` (README, Evaluation,
# for its wall time; --shard K/N splits it over machines). Keys as documented in
# config/suites/smoke.yaml.
#
# Duration: the probing walk moves the base about 7.5 cm per 40 s of simulated time on rigid
# ground (config/scenarios/rigid_2m.yaml), so the 2.3 m from the start to the goal take about
# 1230 s; 2000 s leave that pace room for the alternatives and probes-around that collapsing
# planks ask for. It follows from the walk's pace alone, not from any result on this suite; a
# walk still short of the goal then times out and is reported so.

name: planks_crossing
seeds: 10                    # seeds 1..10 (surefoot-sim eval --seeds N widens)
variants: [probe-blind, baseline]
scenarios:
  - file: ../scenarios/planks.yaml          # tilting planks: 2.3 m to the goal, 1 m of field
    name: planks
    duration: 2000
