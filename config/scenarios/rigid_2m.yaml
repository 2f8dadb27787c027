# Rigid flat ground with the operator's walk: the probing walk's check that no rigid foothold is
# taken for a collapse over 2 m (issue 11). A probing stride moves the base about 7.5 cm in about
# 40 s of simulated time, so 2 m take about 1100 s; the duration leaves room for that. Keys as in
# config/scenarios/flat.yaml.

name: rigid_2m               # shown in logs and metrics
seed: 1                      # seed of a run that names none (surefoot-sim run --seed N overrides)
duration: 1500               # s of simulated time a run may last. (0, 86400]
course_length: 2.0           # m: the run succeeds when the base reaches x >= this. (start.x, 200]
friction: 0.5                # Coulomb coefficient of every terrain surface (the paper's mu_c). [0, 5]

start:                       # base start in W; height = terrain height there + standing height
  x: 0.0                     # m, anywhere on the ground
  y: 0.0                     # m, on the course's centreline
  yaw: 0.0                   # rad, facing +x. [-pi, pi]

elevation_map:               # the simulated robot-centric 2.5D map (sim/elevation_map.h)
  length: 2.0                # m along x of W, centred on the base. [0.1, 20]
  width: 2.0                 # m along y of W. [0.1, 20]
  resolution: 0.02           # m, cell edge. [0.005, min(1, length, width)]
  rate_hz: 10.0              # updates per simulated second. (0, 1000]
  noise_stddev: 0.003        # m, Gaussian noise per cell and update. [0, 0.5]
  rays_per_cell_side: 2      # n x n rays per cell, highest hit kept: 5 mm gaps go unseen. [1, 8]
  max_height: 0.5            # m above the base where rays start; higher surfaces are clipped. (0, 5]
  max_depth: 1.0             # m below the base beyond which nothing is seen (NaN). (0, 10]

terrain:
  type: flat                 # one of flat, steps, planks, rocks, foam; flat has no other keys

walk:                        # the operator's walk, as `surefootctl walk --dir 1,0` would command it
  start: 3.0                 # s of simulated time (later if the robot is not standing yet). [0, duration)
  direction: [1.0, 0.0]      # in the base heading frame, x forward; each in [-1, 1], norm >= 0.1
  probe: true                # the paper's probing walk
