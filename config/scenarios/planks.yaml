# The paper's tilting-plank platform (Medeiros et al., RA-L 2025, Sec. III), the default demo.
# Frames: W, z up, x along the course (the robot walks to +x), y to the robot's left; the ground
# is z = 0. SI units. Every key is required; unknown keys are refused. A ranged key takes a number
# or {min: a, max: b}; each object draws its own value with the run's seed.

name: planks                 # shown in logs and metrics
seed: 1                      # seed of a run that names none (surefoot-sim run --seed N overrides)
duration: 2400               # s of simulated time a run may last: the probing walk moves the base about
                             # 7.5 cm per 40 s stride, so the 2.3 m course takes about 1250 s (the
                             # paper took 6.5 min for 1 m on hardware); the baseline ends far sooner
course_length: 2.6           # m: the run succeeds when the base reaches x >= this (past the field)
friction: 0.5                # Coulomb coefficient of every terrain surface (the paper's mu_c). [0, 5]

start:                       # base start in W; height = terrain height there + standing height
  x: 0.3                     # m, on the deck before the field: all feet on fixed ground
  y: 0.0                     # m, on the beam's line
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
  type: planks               # one of flat, steps, planks, rocks, foam
  # What the paper gives (Sec. III): wooden planks attached to a central beam, each 200 x 250 mm,
  # 4 rows, about 1 m in all, a spring at the end of each plank "so the plank acts as a lever when
  # a force is applied". Every other figure below is the project's assumption, said so beside it,
  # checked against physics; none was chosen for a controller's result (checked for issue 12).
  # The lever: each plank rests with its inner part on the beam and turns about the beam's top
  # edge (|y| = beam_width / 2, at the plank's underside), so a load outboard of that edge tilts
  # the far end down (lifting the inner part off the beam) and a load over the beam only presses
  # it onto the beam. A preloaded spring under the far end holds the plank level until
  # F d > preload x lever + 0.31 N m of the plank's own weight, with d the load's distance
  # outboard of the hinge and lever = hinge to far end = 0.2025 - 0.05 = 0.1525 m; past that it
  # tilts by (F d - preload x lever) / (stiffness x lever^2). Plank index = 2 x row + side (side 0
  # right, y < 0).
  start_x: {min: 0.95, max: 1.05}   # m, near edge of row 0 (the deck ends a gap before it): each
                             # seed shifts the field by up to 5 cm under the same start, so that
                             # seeds put the feet on different parts of the planks. [0, 100]
  rows: 4                    # the paper's 4 rows: 4 x 0.25 m + 3 gaps = 1.015 m. [1, 100]
  plank_length: 0.25         # m along x: the paper's 250 mm (4 of them make its 1 m). [0.05, 2]
  plank_width: 0.20          # m along y, from the centreline out: the paper's 200 mm. [0.05, 2]
  plank_thickness: 0.018     # m: assumed, an 18 mm plywood board. [0.005, 0.2]
  plank_mass: 0.6            # kg: assumed; 0.25 x 0.20 x 0.018 m of plywood (~600 kg/m^3) is
                             # 0.54 kg, plus the spring's fitting. [0.05, 50]
  gap: 0.005                 # m between neighbouring planks: assumed; the paper's planks are
                             # "close enough that the map hardly detects any gap". [0, 0.1]
  beam_width: 0.10           # m: assumed, a 100 mm timber beam (the paper: "a central beam"). The
                             # planks rest on it for |y| < 0.05: there a foot is safe whatever the
                             # spring. [0, gap + 2 plank_width)
  top_height: 0.12           # m, plank top above the ground: assumed. It leaves 0.102 m under a
                             # plank, room for a foot (53 mm sphere) and calf to slide beneath, as
                             # the paper's baseline legs did (Fig. 6c). (plank_thickness, 2]
  spring_stiffness: {min: 800, max: 1200}  # N/m at the far end: assumed (the paper gives none).
                             # Rotational k lever^2 = 19 .. 28 N m/rad: a foot's 100 N at the
                             # robot's nominal stance (|y| = 0.138 m, d = 0.088 m) tilts the plank
                             # 0.03 .. 0.20 rad, more as the foot slides out. [0, 1e6]
  spring_preload: {min: 35, max: 55}       # N at the far end with the plank level: assumed,
                             # placing the collapse limit near the beam as the paper saw it ("most
                             # safe positions ... on top of the beams", balance "in the transition
                             # area in the vicinity of the beam"): with 100 N on the foot the plank
                             # holds for d < 5.3 .. 8.4 cm, i.e. |y| < 0.103 .. 0.134 m. [0, 1e4]
  spring_damping: 20         # N s/m at the far end: assumed. With the plank's 3.7e-3 kg m^2 about
                             # the hinge, critical damping is about 25 N s/m (zeta ~ 0.8): an
                             # unloaded plank springs back in a few tens of ms without ringing (a
                             # bare coil spring damps less, the hinge's friction adds). [0, 1e4]
  max_tilt: 0.5              # rad where the far end stops: assumed, the spring near solid (the far
                             # end's underside then 0.102 - 0.1525 sin 0.5 = 0.029 m above the
                             # ground; with no stop its corner would reach the ground at 0.73
                             # rad). (0, 1.5]
  tilted_threshold: 0.035    # rad (2 deg): ground truth counts a plank as tilted past this. (0, max_tilt]
  missing: []                # plank indices removed (2 x row + side). each in [0, 2 rows)
  missing_share: 0.0         # share of the other planks removed at random (seeded). [0, 1]
  deck:                      # fixed decks flush with the planks, before and after the field
    length_before: 1.5       # m along x before the field. [0, 10]
    length_after: 1.2        # m along x after it. [0, 10]
    width: 0.8               # m along y, centred. [0.1, 10]

walk:                        # optional: the operator's walk for the daemon controller, as
                             # `surefootctl walk --dir X,Y` would command it
  start: 3.0                 # s of simulated time (later if the robot is not standing yet). [0, duration)
  direction: [1.0, 0.0]      # in the base heading frame, x forward; each in [-1, 1], norm >= 0.1
  probe: true                # optional, default true: the paper's probing walk; false (or
                             # surefoot-sim run --no-probe): the MPC-only baseline; run --variant
                             # (each run of a suite has one) decides instead where given
