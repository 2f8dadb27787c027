# A staircase up to a plateau with a patch of rough blocks on it (static boxes, seeded heights).
# Frames: W, z up, x along the course (the robot walks to +x), y to the robot's left; the ground
# is z = 0. SI units. Every key is required; unknown keys are refused. A ranged key takes a number
# or {min: a, max: b}; each object draws its own value with the run's seed.

name: steps                  # shown in logs and metrics
seed: 1                      # seed of a run that names none (surefoot-sim run --seed N overrides)
duration: 600                # s of simulated time a run may last. (0, 86400]
course_length: 4.0           # m: the run succeeds when the base reaches x >= this. (start.x, 200]
friction: 0.5                # Coulomb coefficient of every terrain surface (the paper's mu_c). [0, 5]

start:                       # base start in W; height = terrain height there + standing height
  x: 0.0                     # m, on the ground before the first step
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
  type: steps                # one of flat, steps, planks, rocks, foam
  start_x: 1.0               # m, near edge of the first step. [0, 100]
  width: 1.0                 # m along y, centred on y = 0. [0.1, 10]
  step_count: 3              # steps up to the plateau. [1, 50]
  step_run: {min: 0.28, max: 0.32}    # m along x of each step. [0.05, 2]
  step_rise: {min: 0.04, max: 0.06}   # m up per step. [0, 0.3]
  plateau_length: 2.5        # m along x after the last step (the plateau's top is the sum of rises). [0, 20]
  rough_start: 0.5           # m into the plateau where the rough patch begins. [0, plateau_length]
  rough_length: 1.0          # m along x of the patch (0 = none). [0, plateau_length - rough_start]
  rough_cell: 0.15           # m, edge of one square block (the patch is tiled exactly). [0.02, 1]
  rough_height: {min: -0.03, max: 0.03}  # m, block top relative to the plateau top. [-0.3, 0.3]
