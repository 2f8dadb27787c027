# The small suite whose figure the README shows (scripts/make-figures.sh): the plank field and
# flat ground, three seeds, every variant; durations as in config/suites/paper.yaml. Keys as
# documented in config/suites/smoke.yaml.

name: figures
seeds: 3
variants: [probe-blind, probe-map, baseline]
scenarios:
  - file: ../scenarios/planks.yaml
    duration: 300
  - file: ../scenarios/flat.yaml
    duration: 300
