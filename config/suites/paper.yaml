# The paper's comparison (Medeiros et al., RA-L 2025, Sec. III): the probing walk, blind and with
# the elevation map, against the MPC-only baseline, on the paper's collapsing terrains and on two
# controls whose ground does not give way. Run with `surefoot-sim eval config/suites/paper.yaml`
# (README, Evaluation); keys as documented in config/suites/smoke.yaml.
#
# Durations: each run ends at the goal, at a fall, or at its duration. They leave the crawl
# (measured about 2.7 cm/s on the plank deck: 1.56 m in the first 57 s of walking, seed 1) about
# three times the time it needs to reach the goal, and a walk at 1 cm/s time to cross the
# field; a probing walk slower than that times out and is reported so (the paper's probing walk
# crossed 1 m in 6.5 min on the robot). They were not chosen from any result of either walk.
# This build's probing walk moves about 7.5 cm per 40 s (config/scenarios/rigid_2m.yaml), so its
# runs here end part of the way across; config/suites/planks_crossing.yaml gives it the time to
# cross the plank field.

name: paper
seeds: 10                    # seeds 1..10 (surefoot-sim eval --seeds N widens)
variants: [probe-blind, probe-map, baseline]
scenarios:
  - file: ../scenarios/planks.yaml          # tilting planks: 2.3 m to the goal, 1 m of field
    name: planks
    duration: 300
  - file: ../scenarios/planks_missing.yaml  # the same field with planks removed
    name: planks_missing
    duration: 300
  - file: ../scenarios/rocks.yaml           # loose rocks and bricks: 3.5 m to the goal
    name: rocks
    duration: 400
  - file: ../scenarios/foam.yaml            # control: crushable foam blocks among solid ones
    name: foam
    duration: 300
  - file: ../scenarios/flat.yaml            # control: rigid flat ground, 5 m to the goal
    name: flat
    duration: 300
