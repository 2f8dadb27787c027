# Flat ground with the WBC's three-leg stance: each foot in turn is lifted, held 10 s and put
# down (the issue's "lift any one foot and hold it 10 s with the CoM inside the support
# triangle"). Run it with `surefoot-sim run config/scenarios/three_leg_stance.yaml --controller wbc`;
# metrics.json's "balance" record then has, per lift, the true CoM's smallest margin inside the
# support triangle and the foot's clearance. The daemon controller refuses it (no foot lifts).
# Frames: W, z up, x along the course (the robot walks to +x), y to the robot's left; the ground
# is z = 0. SI units. Every key is required; unknown keys are refused. A ranged key takes a number
# or {min: a, max: b}; each object draws its own value with the run's seed.

name: three_leg_stance       # shown in logs and metrics
seed: 1                      # seed of a run that names none (surefoot-sim run --seed N overrides)
duration: 62                 # s of simulated time a run may last. (0, 86400]
course_length: 5.0           # m: the run succeeds when the base reaches x >= this. (start.x, 200]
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

foot_lifts:                  # optional: three-leg stances for --controller wbc, in order. Each
                             # item: leg (FR, FL, RR, RL); start, s of simulated time, [0, duration)
                             # and not before the previous item's (the request waits until the WBC
                             # stands); hold, s the foot stays up before it is put down, (0, 3600].
                             # 1..64 items.
  - {leg: FL, start: 3.5, hold: 10.0}
  - {leg: FR, start: 17.5, hold: 10.0}
  - {leg: RL, start: 31.5, hold: 10.0}
  - {leg: RR, start: 45.5, hold: 10.0}
