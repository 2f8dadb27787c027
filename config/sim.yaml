# Simulator settings for surefoot-sim and surefootd --hal sim (read by sim/sim_config.h).
# Every key is optional: a missing key keeps the default written here. Unknown keys, wrong types
# and values out of range are refused with file, line, key, value and the allowed range.
# SI units. Ranges are given in brackets.

world:
  time_step_s: 0.001          # physics step (1 kHz). [0.0001, 0.01]; must divide the 4 ms control period
  quick_step: false           # true: dWorldQuickStep (iterative); false: dWorldStep (exact LCP).
                              # Exact: with QuickStep's 20 iterations friction does not converge
                              # and a standing robot's feet creep (10 mm sideways in 50 s under
                              # lateral forces of a newton; 1-2 cm in every turn of the probing
                              # walk); dWorldStep holds them to 0.8 mm in 50 s for 11 % more CPU
                              # on the plank field (tests/sim/robot_sim_test.cc, AStanding...).
  solver_iterations: 20       # dWorldQuickStep iterations (with quick_step: true). [1, 1000]
  gravity_mps2: 9.81          # along -z of W. [0, 20]
  max_contacts_per_pair: 4    # contact points one geom pair may create. [1, 64]
  self_collision: true        # true: the robot's non-adjacent links collide (legs with other legs,
                              # the trunk with thighs, calves and feet); adjacent links never do
                              # (sim/robot_sim.h says why and which pairs). true or false
  foot_contact:               # every robot geom (URDF <collision>) against the terrain, and against
                              # itself (soft contact)
    friction: 0.5             # Coulomb mu for geoms the terrain does not describe; the terrain's
                              # own friction (scenario `friction`) applies on terrain. [0, 10]
    stiffness_n_per_m: 1.0e5  # normal stiffness per contact point: 0.6 mm sink per foot standing. [100, 1e9]
    damping_n_s_per_m: 2000   # normal damping per contact point (about critical for a quarter robot). [0, 1e7]

motors:                       # per joint type, the same on every leg. Torque limits are the URDF's
                              # efforts (35.278, 35.278, 44.4 N m) unless torque_limit_nm is given.
  # Unitree publishes no velocity-torque curve for the Aliengo. Assumed here: the full torque up to
  # half the URDF velocity limit, falling linearly to zero at 1.5 times it.
  hip:
    full_torque_speed_radps: 10.0   # full torque up to this joint speed. [0, no_load_speed_radps)
    no_load_speed_radps: 30.0       # no torque left at this speed when driving. (0, 1000]
    viscous_damping_nm_s: 0.1       # joint viscous damping (tau -= b qd). [0, 100]
    coulomb_friction_nm: 0.3        # joint dry friction. [0, 100]
    damping_kd_nm_s: 2.0            # kd of the damping mode when a command gives none. [0, 100]
  thigh:
    full_torque_speed_radps: 10.0
    no_load_speed_radps: 30.0
    viscous_damping_nm_s: 0.1
    coulomb_friction_nm: 0.3
    damping_kd_nm_s: 2.0
  calf:
    full_torque_speed_radps: 8.0
    no_load_speed_radps: 24.0
    viscous_damping_nm_s: 0.1
    coulomb_friction_nm: 0.3
    damping_kd_nm_s: 2.0

sensors:
  # Joint side, as the MIT motor protocol reports it: noise, then a `bits`-bit field spanning the
  # range symmetrically about zero.
  position_range_rad: 25.0        # (0, 1000]; 16 bits over 25 rad = 3.8e-4 rad a count
  position_bits: 16               # [2, 32]
  position_noise_rad: 2.0e-4      # std per sample. [0, 1]
  velocity_range_radps: 130.0     # (0, 10000] (+-65 rad/s)
  velocity_bits: 12               # [2, 32]
  velocity_noise_radps: 0.02      # [0, 10]
  torque_range_nm: 90.0           # (0, 10000] (+-45 N m)
  torque_bits: 12                 # [2, 32]
  torque_noise_nm: 0.1            # on the motor's current-based torque. [0, 100]
  # Motor temperature: first order towards ambient + rise * tau^2.
  ambient_temperature_c: 25.0     # [-40, 80]
  temperature_rise_c_per_nm2: 0.02  # steady-state rise per (N m)^2. [0, 10]
  temperature_time_constant_s: 120.0  # (0, 1e5]
  # IMU at the trunk origin, axes of B. Biases are drawn once per run (seeded).
  orientation_noise_rad: 1.0e-3   # std of a small random rotation of the attitude. [0, 1]
  gyro_noise_radps: 3.0e-3        # [0, 10]
  gyro_bias_radps: 5.0e-3         # std of the constant bias per axis. [0, 10]
  accel_noise_mps2: 0.05          # [0, 100]
  accel_bias_mps2: 0.05           # std of the constant bias per axis. [0, 100]

hardware:                         # the simulated hal::Hardware lifecycle
  activate_kp_nm_per_rad: 0.0     # kp latched at Activate (command := measured pose). [0, 500]
  deactivate_damping_s: 0.5       # Deactivate damps this long, then switches the motors off. [0, 60]
  max_temperature_c: 90.0         # above this a joint reports over-temperature. [0, 200]

evaluation:                       # how a run is judged (metrics.json; sim/run_judge.h)
  # A fall: the base below a height no controlled gait reaches. The gait holds the base at 0.40 m
  # (controller.yaml gait.nominal_height_m) and a run starts standing; at 0.15 m the trunk's
  # underside is 9 cm above the terrain and the knees are within 0.13 rad of their flexion limit
  # (aliengo.urdf: calf -2.775 rad), a crouch no gait of this controller uses. [0, 2]
  fall_min_height_m: 0.15         # m, trunk origin over the nominal terrain under it
  # A fall: a tilt past which no recovery is possible. At 60 deg of roll about the downhill feet
  # the CoM of the robot standing 0.40 m high on feet 0.28 m apart lies 0.28 m outside them and
  # the downhill hips are at half their standing height: only a quick step out beyond the CoM and
  # a push back through 60 deg could right it, which no crawl (one leg at a time, 4 s strides)
  # can do. The figure is kept from the first runner (it lies between the ~20 deg at which the
  # standing robot starts to tip sideways and 90 deg, on its side); the resting rules below
  # usually call such a fall first. (0, 180]
  fall_max_tilt_deg: 60.0         # deg, trunk z axis from vertical
  # A fall: the trunk or a thigh rests on the terrain, i.e. it carries part of the robot's weight
  # for a while, not for an impact. A fifth of the weight (49 N) is less than a crawling stance
  # leg's share (a quarter to a third) and far more than a link brushing past an edge. (0, 1]
  fall_rest_weight_share: 0.2     # of m g, upward terrain force on the trunk box or on one thigh box
  # Time constant of the low-pass filter on that force: a 20 ms impact stays below the limit
  # unless it exceeds 2.6 times the weight; a link resting with a third of the weight crosses it
  # after 0.23 s (0.25 ln 2.5), with the whole weight after 0.06 s (a crawl stride lasts 4 s). (0, 10]
  fall_rest_time_constant_s: 0.25 # s
  # A leg is trapped while part of it is beneath a plank and the plank bears on it
  # (sim/ground_truth.h, PlankOnLeg) with at least this force, the plank's contacts with the leg
  # summed along their normals: just above the contact solver's residue, so that any real push
  # counts, as the definition asks (the plank's own weight is 6 N). (0, 1000]
  trap_min_force_n: 1.0           # N
  # A contact (thigh, calf, hip on the terrain) or a trapping that ends and starts again within
  # this is one episode: contacts flicker at the 1 kHz step while a link slides along an edge;
  # 0.1 s is a fortieth of a 4 s crawl stride. [0, 10]
  episode_merge_gap_s: 0.1        # s
  stop_on_fall: true              # end the run at the first fall (true or false)
