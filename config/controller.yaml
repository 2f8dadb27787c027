# Surefoot's controller parameters. Loaded and validated by LoadControllerConfig
# (config/config_loader.h): every key below is required, unknown keys are refused, and each value
# must lie in the range given in its comment ("(a, b]": a excluded, b included). SI units.
# Sources: "paper" = V. S. Medeiros, G. B. Dessy, T. Boaventura, M. Becker, C. Semini and
# V. Barasuol, "Load-bearing Assessment for Safe Locomotion of Quadruped Robots on Collapsing
# Terrain", IEEE Robotics and Automation Letters, 2025, by section; "Table I" = its
# barrier-parameter table; ALIENGO = docs/aliengo-parameters.md, by section;
# OCS2 = leggedrobotics/ocs2 ocs2_legged_robot/config/mpc/task.info; VFA = O. Villarreal,
# V. Barasuol, M. Camurri, L. Franceschi, M. Focchi, M. Pontil, D. G. Caldwell and C. Semini,
# "Fast and Continuous Foothold Adaptation for Dynamic Locomotion through CNNs", IEEE Robotics
# and Automation Letters, 2019 (its heuristic criteria); "project" = chosen here, to be tuned in
# simulation.

loops:
  wbc_rate_hz: 250.0  # rt loop (HAL read, estimation, WBC, HAL write), Hz, [10, 2000]. Paper IV.
  mpc_rate_hz: 100.0  # MPC loop, Hz, (0, 1000], <= wbc_rate_hz. Paper IV.

gait:
  stride_duration_s: 4.0        # crawl stride (one leg at a time), s, (0, 60]. Paper II-B.3.
  target_distance_m: 0.10       # base target per stride, m, (0, 0.5]; 25 % of leg height.
                                # Paper III-1 (PRE_OPT).
  step_height_m: 0.08           # swing apex above the lift-off/touch-down line, m, (0, 0.3].
                                # Project (OCS2 swingHeight 0.1, lower for a slow crawl).
  liftoff_velocity_mps: 0.2     # foot velocity along the normal at lift-off, m/s, [0, 2].
                                # OCS2 liftOffVelocity.
  touchdown_velocity_mps: -0.2  # foot velocity along the normal at touch-down (negative: down),
                                # m/s, [-2, 0]. Project (OCS2 -0.4; softer for probing).
  nominal_height_m: 0.40        # base height above the local ground, m, [0.1, 1], and (0.1, 0.7)
                                # as the WBC's stand height. legged_control Aliengo comHeight 0.4
                                # (ALIENGO §7).

mpc:
  horizon_s: 1.0              # prediction horizon, s, (0, 10]. Paper II-C, IV.
  dt_s: 0.015                 # shooting interval, s, (0, 0.1], <= horizon_s, at most 1000
                              # intervals. Paper IV. dt does not divide 1.0 s: the horizon is
                              # ceil(horizon/dt - 1e-9) = 67 intervals, the last 0.010 s
                              # (CalcMpcIntervalCount in config/controller_config.h).
  sqp_iterations: 1           # SQP iterations per MPC call (real-time iteration), integer
                              # [1, 50]. OCS2 runtimeMaxNumIterations.
  sqp_threads: 1              # threads that linearise the SQP's stages, the mpc thread included,
                              # integer [1, 16]. The workers inherit the scheduling of the
                              # thread that builds the controller (in surefootd the main thread:
                              # not SCHED_FIFO, not pinned), so more than one helps only where a
                              # core is idle. OCS2 nThreads.
  sqp_iterations_on_replan: 3  # SQP iterations of the first MPC call after the probing walk
                               # changed its motion plan (probing/probing_machine.h, a revision:
                               # a lift-off, a press, LEG_UP after a collapse), integer [1, 50].
                               # One real-time iteration from a warm start that an unforeseen
                               # change (a pressed foot's force gone) has made far from the
                               # optimum overshoots: on tests/probing/plank_end.yaml the plan's
                               # normal forces swung between -450 and +380 N each call for 0.4 s
                               # and the base rolled 0.58 rad; with 3 they stayed 20-105 N and
                               # the tilt 0.21 rad. Fewer than sqp_iterations count as that.
                               # Project (3: the first value tried; 2 was not).
  friction_coefficient: 0.5   # mu_c of the friction cone, (0, 2]. Paper II-B.5.
  support_polygon_margin_m: 0.02  # alpha, inward offset of the support polygon, m, [0, 0.2].
                                  # Paper II-C eq. (support polygon); value: project.
  max_normal_force_n: 400.0   # upper contact-force limit f_n, N, (0, 5000]. Project (about 1.6 x
                              # the 24.9 kg robot's weight on one foot).
  # Cost weights, diagonals of Q, R, W_p, W_v (paper II-B.4); the OCS2 legged_robot values.
  q_momentum: [15.0, 15.0, 30.0, 5.0, 10.0, 10.0]  # Q on h_com / mass (linear x, y, z; angular
                                                   # x, y, z), each [0, 1e6]. OCS2 Q.
  q_base: [500.0, 500.0, 500.0, 100.0, 200.0, 200.0]  # Q on base pose (x, y, z, yaw, pitch,
                                                      # roll), each [0, 1e6]. OCS2 Q.
  q_joint: 20.0               # Q per joint position, [0, 1e6]. OCS2 Q.
  r_force: 0.001              # R per contact-force component, (0, 1e6] (R must be positive
                              # definite). OCS2 R: 1.0 x scaling 1e-3.
  r_joint_velocity: 5.0       # R per joint velocity, (0, 1e6]. OCS2 R: 5000 x scaling 1e-3.
  w_foot_position: 100.0      # W_p per swing-foot position component, [0, 1e6]. Project (OCS2
                              # tracks feet by constraints only).
  w_foot_velocity: 1.0        # W_v per swing-foot velocity component, [0, 1e6]. Project.
  # Relaxed log-barrier (mu: weight, delta: where log turns quadratic) of each inequality
  # constraint; each mu in (0, 1e4], each delta in (0, 1e3]. Table I (paper II-C).
  friction_cone: {mu: 10.0, delta: 0.1}
  foot_placement: {mu: 0.1, delta: 0.005}
  joint_position_limits: {mu: 0.1, delta: 0.01}
  joint_velocity_limits: {mu: 0.1, delta: 0.1}
  contact_force_limits: {mu: 1.0, delta: 0.5}
  support_polygon: {mu: 100.0, delta: 0.02}
  probing_force: {mu: 0.7, delta: 0.7}

probing:
  envelope_hold_s: 0.1          # each GRF-envelope force held this long, s, (0, 5], at least one
                                # MPC period. Paper II-C.
  alternative_footholds: 3      # alternatives ahead of the probing point, integer [0, 10].
                                # Paper III-3.
  alternative_spacing_m: 0.075  # spacing of the alternatives, m, (0, 0.5]. Paper III-3.
  probe_around_points: 4        # points probed around a foothold (front, back, left, right),
                                # integer [0, 16]. Paper III-5.
  probe_around_radius_m: 0.025  # their distance from the foothold (footpad radius), m, (0, 0.2].
                                # Paper III-5.
  collapse_displacement_m: 0.03  # foot motion while probing that means collapse, m, (0, 0.2].
                                 # Paper III-5.
  max_leg_extension_m: 0.46     # hip-to-foot distance where descending stops, m, (0, 1]. Project:
                                # thigh + calf = 0.5 m (ALIENGO §4); 0.46 keeps the calf at
                                # about -0.8 rad, inside its -0.646 limit.
  # The motions of one leg's turn (probing/probing_machine.h). Project values, chosen from the
  # crawl's timing (a 1 s slot per leg: half on four feet, half swinging) and the Aliengo's size.
  shift_duration_s: 1.0         # base move into the support triangle of the other three legs
                                # before the swing, s, (0, 10]. Paper II-D step 4 (MOVE).
  support_margin_m: 0.05        # CoM distance inside that triangle the move aims for (at the
                                # point nearest the foothold to probe), m, [0, 0.2]; the swing
                                # starts once the estimated CoM is at least
                                # mpc.support_polygon_margin_m inside. As balance.com_margin_m.
  trusted_load_factor: 1.0      # ... and, as far as the triangle allows (so too while a foot
                                # presses; the press's own force, which mostly loads the
                                # diagonal foot, is not counted: README, "What stops the other
                                # four"), where no stance foot carries (quasi-statically, m g
                                # shared by the CoM's place in the triangle) more than this times
                                # the largest normal force it held while it was probed: a
                                # foothold is trusted with what it was shown to hold, no more
                                # (the start's footholds: any load; where no point meets every
                                # limit, the least overload). [0, 10], 0: no limit. Project (1:
                                # exactly what was shown).
  swing_duration_s: 0.5         # swing to a probing foothold, s, (0, 10]: the crawl's 4 s stride
                                # / 4 legs x half the slot.
  around_swing_duration_s: 0.4  # step to a probe-around point and back, s, (0, 10].
  around_step_height_m: 0.03    # apex of that step above the foothold, m, (0, 0.3].
  press_depth_m: 0.02           # each swing aims this far below the expected foothold, so that
                                # contact comes before the swing ends, m, [0, 0.1]. As
                                # balance.press_depth_m.
  descend_speed_mps: 0.1        # late contact: the foot keeps descending this fast, m/s, (0, 2].
  descend_depth_m: 0.15         # ... at most this far below the expected foothold (the leg's
                                # extension usually stops it first), m, (0, 0.5].
  blocked_contact_m: 0.05       # a foot that rests at least this far above the deepest point of
                                # its descent once the descent's dwell is over stands on
                                # something: contact, even where the contact force stayed under
                                # contact_force_threshold_n (a blocked swing foot pushes only
                                # what the swing's stiffness gives: on the plank field, seed 5,
                                # a foot on its safe foothold 15 cm above that point read
                                # 28-29.6 N for 0.4 s and was taken for a foothold gone). The
                                # probe's presses, not this, then test the foothold. m, (0, 0.5].
                                # Project (a free foot is within 1 cm of its reference there).
  settle_s: 0.2                 # from contact to the first envelope force, s, [0, 5]: the
                                # base moves to probe_support_margin_m meanwhile.
  probe_support_margin_m: 0.03  # while pressing, the CoM is this far inside the other three
                                # legs' triangle, at its point nearest the probing foot, m,
                                # [mpc.support_polygon_margin_m, 0.2]. Paper II-C: to press hard
                                # the base should move towards the foot, as far as the support
                                # polygon allows (1 cm more than the MPC's own margin). It also
                                # sets the diagonal foot's share of the weight while the press
                                # adds its force to that foot: margin / (the diagonal's distance
                                # to the opposite edge, ~0.24 m), ~26 N at 3 cm, ~44 N at 5 cm.
                                # (It was chosen when the probe reports read each hold at its
                                # end and showed a front foot pressing 80 N of 110-120; read over
                                # the holds, 92-100 % of the heaviest at 3 cm and at 5 cm alike,
                                # 50 s on flat ground.) Project.
  leg_up_lift_m: 0.12           # LEG_UP: the foot is held this far above its nominal stance
                                # point below the hip, m, (0, 0.3]. Paper II-D step 5.
  leg_up_duration_s: 0.4        # time to lift it there, s, (0, 10].
  planning_timeout_s: 5.0       # longest wait for the stride TO before the walk stops, s,
                                # (0, 60] (it takes about 0.05 s).
  stance_collapse_retakes: 0    # a stance foot whose foothold gave way under a later load goes
                                # back to its previous safe foothold; then it takes its turn
                                # again (probed anew, its load then limited to what that probe
                                # showed) up to this many times per leg and stride, after which
                                # the walk stops. Integer [0, 10]; 0: the walk stops at once, as
                                # the paper's RETURN_SAFE ends the walk (II-D). 0 is what the
                                # plank evaluation in the README measured; with 1 (at da4d61c,
                                # the five seeds that stopped there) two crossed, two stopped
                                # a little later and one fell; with 1 at 247c702 (a retake
                                # starts after the attempt that gave way) one crossed, three
                                # stopped and one fell.

estimation:
  contact_force_threshold_n: 30.0  # normal force that counts as contact, N, (0, 1000]. Paper
                                   # III-4 (value: project, about half a foot's share of weight).
  contact_samples: 3               # successive samples over the threshold, integer [1, 100].
                                   # Paper II-D.
  momentum_observer_gain: 50.0     # momentum-observer gain, 1/s, (0, 1000]. Project.
  base_state:  # the base state Kalman filter (IMU + leg kinematics, estimation/
               # base_state_estimator.h): noise standard deviations. Project values for the
               # Aliengo's IMU and encoders at 250 Hz.
    accel_noise_mps2: 0.2                  # IMU specific force per axis, m/s^2, (0, 100].
    stance_foot_noise_m_per_sqrt_s: 0.002  # stance-foot random walk (slip), m/sqrt(s), (0, 10].
    swing_foot_noise_m_per_sqrt_s: 1.0     # swing-foot random walk, m/sqrt(s), (0, 100].
    kinematics_noise_m: 0.003              # foot position from the kinematics, m, (0, 1].
    stance_velocity_noise_mps: 0.05        # no-slip constraint of a stance foot, m/s, (0, 100].
    swing_velocity_noise_mps: 1000.0       # the same for a swing foot (no information: large),
                                           # m/s, (0, 1e6].
    initial_position_sigma_m: 0.01         # initial position uncertainty, m, (0, 10].
    initial_velocity_sigma_mps: 0.05       # initial velocity uncertainty, m/s, (0, 10].
    max_dt_s: 0.05                         # a longer gap between samples counts as this, s,
                                           # (0, 1], >= 1 / loops.wbc_rate_hz.
  gyro_bias:   # the gyro's constant bias, learned from the IMU's attitude (estimation/
               # gyro_bias.h): unlearned, 5e-3 rad/s of roll-rate bias drifts the base estimate
               # and the stored footholds about 0.5 mm/s sideways. Project values.
    window_s: 2.0                          # the integrated rate is compared with the measured
                                           # attitude over this, s, (0, 60].
    gain: 0.2                              # share of each window's residual taken into the
                                           # bias, [0, 1] (0: no learning).

wbc:
  kp_linear: [1000.0, 1000.0, 1500.0]  # base position stiffness (x, y, z), N/m, each [0, 1e5].
                                       # Project, for the 25 kg robot.
  kd_linear: [100.0, 100.0, 150.0]     # base velocity damping, N s/m, each [0, 1e4]. Project.
  kp_angular: [300.0, 300.0, 200.0]    # base orientation stiffness (roll, pitch, yaw), N m/rad,
                                       # each [0, 1e5]. Project.
  kd_angular: [30.0, 30.0, 20.0]       # base angular damping, N m s/rad, each [0, 1e4]. Project.
  kp_swing: [400.0, 400.0, 400.0]      # swing-foot Cartesian stiffness (x, y, z), N/m, each
                                       # [0, 1e5]. Project.
  kd_swing: [20.0, 20.0, 20.0]         # swing-foot damping, N s/m, each [0, 1e4]. Project.
  min_normal_force_n: 5.0       # lower bound of f_n in the force-distribution QP, N, [0, 1000],
                                # < max_normal_force_n. Project (keeps stance feet loaded).
  max_normal_force_n: 400.0     # upper bound of f_n, N, (0, 5000]. Project, as mpc.
  force_bias_weight: 0.001      # weight of the MPC forces as the QP's bias, (0, 1e6] (> 0 keeps
                                # the QP strictly convex). Paper IV (forces as a bias); value:
                                # project.
  probing_force_weight: 1.0     # weight of the probing foot's MPC force while it presses an
                                # envelope force, added to force_bias_weight for that foot, [0,
                                # 1e6]. With the wrench weights of 1 (force) and 10 (torque) it
                                # makes the QP give that foot the MPC's force and distribute the
                                # wrench over the other three (paper Fig. 8: the force estimated
                                # from the joint torques follows the envelope). Project.
  friction_coefficient: 0.5     # friction cone in the QP, (0, 2]. Paper II-B.5.
  wrench_weights: [1.0, 1.0, 1.0, 10.0, 10.0, 10.0]  # QP weights of the wrench error: force
                                # (x, y, z), torque (x, y, z), each (0, 1e6]. Torque weighs more:
                                # a foot's lever is 0.2-0.3 m. Project.
  compensate_disturbance: true  # subtract the momentum observer's external wrench from the
                                # desired wrench, true or false. Paper II (Focchi 2020).
  max_compensated_force_n: 150.0   # limit of the compensated external force, N, (0, 5000], so a
                                   # bad estimate cannot command an arbitrary wrench. Project.
  max_compensated_torque_nm: 40.0  # limit of the compensated external torque, N m, (0, 1000].
                                   # Project.
  torque_limit_fraction: 1.0    # share of each joint's URDF effort limit the WBC may use, (0, 1].
                                # Project.
  stance_release_speed_mps: 1.0  # a stance foot moving faster than this (estimated, in W)
                                # has lost its ground (a foam block crushed, a plank gave way
                                # under a press): that cycle its leg gets the swing damping
                                # towards zero foot velocity instead of its contact force, so
                                # that a leg pushing into ground that is gone is braked, not
                                # accelerated past its joint velocity limit (where the safety
                                # supervisor latches damping: paper suite at 247c702, foam seed
                                # 10, FR's calf from 1.7 to 17 rad/s in 8 ms). m/s, (0, 10].
                                # Project: a standing foot moves under 0.05 m/s, a swing
                                # touches down at gait.touchdown_velocity_mps; the crushed
                                # block's foot passed 1 m/s in the first cycle after it gave way.

balance:  # the WBC's three-leg stance (wbc/balance_modes.h): the CoM moves into the support
          # triangle of the other three feet, the leg unloads, the foot lifts and is held, then
          # it is lowered, reloaded and the CoM moves back. The stand holds gait.nominal_height_m
          # (which must lie in (0.1, 0.7) for it). Paper II-D step 4; values: project.
  com_margin_m: 0.05              # CoM distance inside the support triangle, m, [0, 0.2].
  shift_duration_s: 1.0           # CoM shift into (and out of) the triangle, s, (0, 10].
  unload_duration_s: 0.3          # leg's normal force ramped down to zero, s, (0, 10].
  lift_height_m: 0.08             # foot raised this far above its lift-off point, m, (0, 0.3].
  lift_duration_s: 0.5            # time to raise the foot, s, (0, 10].
  lower_duration_s: 0.6           # time from the hold down to press_depth_m below the lift-off
                                  # point (contact ends it early), s, (0, 10].
  press_depth_m: 0.02             # how far below the lift-off point the descent aims, m, [0, 0.1].
  reload_duration_s: 0.12         # time to press the put-down foot to reload_force_n, s, (0, 10].
  reload_force_n: 60.0            # that press force (about a foot's share of the weight), N,
                                  # (0, 1000], < wbc.max_normal_force_n.
  height_change_duration_s: 1.0   # move to the stand height when balancing starts, s, (0, 10].

stand_up:
  duration_s: 2.0   # joint-PD interpolation from the measured to the nominal pose, s, (0, 60].
                    # Project.
  kp: 80.0          # joint stiffness while standing up, N m/rad, [0, 1000] and inside every
                    # motor model's kp range (CheckConfigsCompatible). Project, between the SDK
                    # example's 20 and Gazebo's 100..300 (ALIENGO §8).
  kd: 2.0           # joint damping while standing up, N m s/rad, [0, 100] and inside every motor
                    # model's kd range. SDK example (ALIENGO §8).
  damping_kd: 2.0   # joint damping of the damping mode (zero stiffness), N m s/rad, [0, 100] and
                    # inside every motor model's kd range. Project.

terrain:  # the elevation map in the loop and the Visual Foothold Adaptation (terrain/vfa.h, the
          # VFA's criteria). Paper II-A, II-B.5.
  map:    # maps as the controller takes them: the simulator's ray caster (sim/elevation_map.h),
          # or on the robot DDS topic surefoot_elevation_map (daemon/map_intake.h)
    frame: odom              # the frame every map must be in, the controller's odometry frame W;
                             # a DDS map in another is refused. 1 to 31 characters. Project.
    max_age_s: 0.5           # a map older than this is refused on arrival and not used by the VFA
                             # (the safe region is then the whole plane, paper II-B.5), s,
                             # (0, 10]. Project: five periods of the simulated 10 Hz map.
    max_future_s: 0.1        # a DDS map stamped further ahead of the daemon's wall clock is
                             # refused (clock skew), s, [0, 10]. Project.
    min_resolution_m: 0.005  # a map's cell edge must lie in [min, max], m, (0, max_resolution_m].
                             # Project (the simulated map's lower bound).
    max_resolution_m: 0.2    # m, (0, 1]. Project: coarser cells than 20 cm cannot show a hole the
                             # 5.3 cm foot could fall into.
    max_abs_height_m: 100.0  # largest |height| of a known cell in the frame, m, (0, 1e4]. Project.
  vfa:
    enabled: true            # the VFA runs for map-aided walks (surefootctl walk --map, a
                             # scenario walk's use_map); false: every walk is blind. true or
                             # false. Paper II-B.5.
    window_cells: 15         # foothold height map: map cells per side around each reference
                             # foothold, odd integer [3, 31]. Paper II-A (15 x 15).
    max_height_stddev_m: 0.02  # map uncertainty: a cell whose height's standard deviation exceeds
                               # this is unsafe, m, (0, 1]. Paper II-A (map uncertainty); value:
                               # project, about 7 x the simulated map's 3 mm noise.
    edge_radius_m: 0.05      # edge proximity: a cell with an edge (a step of more than
                             # edge_height_m, or an unknown cell) within this radius is unsafe, m,
                             # (0, 0.5]. VFA; value: project, the 2.65 cm foot radius
                             # (config/aliengo.urdf) and about one 2 cm cell.
    edge_height_m: 0.03      # m, (0, 1]. Project: over 7 standard deviations of the difference of
                             # two simulated map cells, a quarter of the planks' 12 cm.
    roughness_radius_m: 0.04  # terrain roughness and slope: a plane is fitted over the cells
                              # within this radius, m, (0, 0.5]. VFA; value: project, the foot's
                              # footprint and a cell.
    max_roughness_m: 0.02    # largest residual to that plane, m, (0, 1]. Project.
    max_slope_rad: 0.35      # steepest safe plane, rad, (0, 1.5]. Project: 20 deg, inside the
                             # 26.6 deg friction cone of mpc.friction_coefficient 0.5.
    min_leg_extension_m: 0.15  # reach: thigh joint to foot centre at touch-down at least this
                               # (and at most probing.max_leg_extension_m), m,
                               # [0, probing.max_leg_extension_m). Project (a folded leg).
    shin_radius_m: 0.02      # leg collision: the calf is a capsule of this radius from the knee
                             # to the foot, m, (0, 0.2]. VFA; value: project, the calf's 2.1 x
                             # 1.6 cm collision box (config/aliengo.urdf) and 1 cm of margin.
    swing_tolerance_m: 0.01  # foot trajectory collision: how far the terrain may rise above the
                             # swinging foot's lowest point, m, [0, 0.1]. VFA; value: project,
                             # about 3 standard deviations of the simulated map's noise.
