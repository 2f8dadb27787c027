# Blocks flush at one height, some of them crushable foam: a foam block holds a load below its
# threshold and gives way above it (it sinks by its crush depth and stays down). From above the
# field is flat: only probing tells foam from solid.
# Frames: W, z up, x along the course (the robot walks to +x), y to the robot's left; the ground
# is z = 0. SI units. Every key is required; unknown keys are refused. A ranged key takes a number
# or {min: a, max: b}; each object draws its own value with the run's seed.

name: foam                   # shown in logs and metrics
seed: 1                      # seed of a run that names none (surefoot-sim run --seed N overrides)
duration: 900                # s of simulated time a run may last. (0, 86400]
course_length: 2.6           # m: the run succeeds when the base reaches x >= this. (start.x, 200]
friction: 0.5                # Coulomb coefficient of every terrain surface (the paper's mu_c). [0, 5]

start:                       # base start in W; height = terrain height there + standing height
  x: 0.3                     # m, on the deck before the field: all feet on fixed ground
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
  type: foam                 # one of flat, steps, planks, rocks, foam
  start_x: 1.0               # m, near edge of row 0 (the deck ends a gap before it). [0, 100]
  rows: 4                    # along x. [1, 100]
  cols: 3                    # along y, centred on y = 0. Index = row x cols + col, col 0 at the right. [1, 100]
  block_size: 0.25           # m, edge along x and y. [0.02, 2]
  gap: 0.005                 # m between blocks. [0, 0.5]
  height: 0.10               # m, top above the ground (solid and foam alike). [0.01, 2]
  crushable_share: 0.5       # share of blocks that are foam (seeded). [0, 1]
  crush_threshold: {min: 50, max: 250}  # N, load a foam block holds. [0, 1e5]
  crush_window: 0.02         # s, time constant of the load filter (a short impact does not break it). [0.001, 1]
  crush_depth: {min: 0.03, max: 0.06}   # m a broken block sinks at most. (0, height]
  crushed_resistance: 10.0   # N a broken block still resists with while it sinks. [0, 1e4]
  block_mass: 0.2            # kg of a foam block. [0.01, 100]
  contact_stiffness: 2.0e4   # N/m of the foam's surface (rigid surfaces: the world's ERP/CFM). [1e2, 1e8]
  contact_damping: 200.0     # N s/m of the foam's surface. [0, 1e6]
  deck:                      # fixed decks flush with the blocks, before and after the field
    length_before: 1.5       # m along x before the field. [0, 10]
    length_after: 1.2        # m along x after it. [0, 10]
    width: 0.8               # m along y, centred. [0.1, 10]

walk:                        # optional: the operator's walk for the daemon controller (as
                             # surefootctl walk --dir X,Y); the evaluation suites cross the course
                             # with it
  start: 3.0                 # s of simulated time (later if the robot is not standing yet). [0, duration)
  direction: [1.0, 0.0]      # in the base heading frame, x forward; each in [-1, 1], norm >= 0.1
  probe: true                # optional, default true: the paper's probing walk; false (or
                             # surefoot-sim run --no-probe): the MPC-only baseline; run --variant
                             # (each run of a suite has one) decides instead where given
