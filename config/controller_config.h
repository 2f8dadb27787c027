#pragma once
/// @file
/// The controller's parameters (config/controller.yaml), as plain values. Defaults are the paper's
/// (Medeiros et al., "Load-bearing Assessment for Safe Locomotion of Quadruped Robots on
/// Collapsing Terrain", IEEE RA-L 2025, Secs. II-III and Table I); every field is
/// documented, with its unit and allowed range, in config/controller.yaml and validated by
/// LoadControllerConfig (config/config_loader.h).

#include <array>
#include <cmath>
#include <filesystem>
#include <string>

namespace surefoot::config {

/// Relaxed log-barrier parameters of one inequality constraint (Grandia 2022; paper Table I).
struct BarrierParams {
  double mu = 0.1;      ///< barrier weight, > 0
  double delta = 0.01;  ///< relaxation (switch from log to quadratic), > 0
};

struct LoopConfig {
  double wbc_rate_hz = 250.0;  ///< rt loop (HAL read, estimation, WBC, HAL write)
  double mpc_rate_hz = 100.0;  ///< MPC loop
};

struct GaitConfig {
  double stride_duration_s = 4.0;     ///< crawl, one leg at a time
  double target_distance_m = 0.10;    ///< target base displacement per stride (25 % of leg height)
  double step_height_m = 0.08;        ///< swing apex above the straight line lift-off -> touch-down
  double liftoff_velocity_mps = 0.2;  ///< normal velocity at lift-off
  double touchdown_velocity_mps = -0.2;  ///< normal velocity at touch-down (negative: downward)
  double nominal_height_m = 0.40;        ///< nominal base height above the local ground
};

struct MpcConfig {
  double horizon_s = 1.0;
  double dt_s = 0.015;
  int sqp_iterations = 1;                  ///< real-time iterations per MPC call
  int sqp_threads = 1;                     ///< threads of the SQP's linearisation, caller included
  int sqp_iterations_on_replan = 3;        ///< the probing walk's first call after a plan change
  double friction_coefficient = 0.5;       ///< mu_c of the friction cone
  double support_polygon_margin_m = 0.02;  ///< alpha: inward offset of the support polygon
  double max_normal_force_n = 400.0;       ///< contact force limit (upper bound of f_n)
  // Cost weights (diagonals): Q over the state, R over the input, W_p / W_v over foot tracking.
  std::array<double, 6> q_momentum{};  ///< h_com / robot mass (linear, angular), as in OCS2
  std::array<double, 6> q_base{};      ///< base pose (x, y, z, yaw, pitch, roll)
  double q_joint = 0.0;                ///< per joint position
  double r_force = 0.0;                ///< per contact-force component
  double r_joint_velocity = 0.0;       ///< per joint velocity
  double w_foot_position = 0.0;
  double w_foot_velocity = 0.0;
  // Relaxed-barrier parameters per inequality constraint (paper Table I).
  BarrierParams friction_cone{10.0, 0.1};
  BarrierParams foot_placement{0.1, 0.005};
  BarrierParams joint_position_limits{0.1, 0.01};
  BarrierParams joint_velocity_limits{0.1, 0.1};
  BarrierParams contact_force_limits{1.0, 0.5};
  BarrierParams support_polygon{100.0, 0.02};
  BarrierParams probing_force{0.7, 0.7};
};

struct ProbingConfig {
  double envelope_hold_s = 0.1;   ///< each envelope force held this long
  int alternative_footholds = 3;  ///< alternatives ahead of the probing point
  double alternative_spacing_m = 0.075;
  int probe_around_points = 4;  ///< front, back, left, right
  double probe_around_radius_m = 0.025;
  double collapse_displacement_m = 0.03;  ///< foot motion while probing that means collapse
  double max_leg_extension_m = 0.46;      ///< hip-to-foot distance where descending stops
  // The motions of one leg's turn (probing/probing_machine.h); project values.
  double shift_duration_s = 1.0;       ///< base move into the other three legs' polygon, s
  double support_margin_m = 0.05;      ///< CoM distance inside that triangle the move aims for, m
  /// While another leg is up, a stance foot carries at most this times the largest normal force
  /// it held when it was probed (0: no limit).
  double trusted_load_factor = 1.0;
  double swing_duration_s = 0.5;       ///< swing to a probing foothold, s
  double around_swing_duration_s = 0.4;  ///< step to a probe-around point (and back), s
  double around_step_height_m = 0.03;  ///< apex of that step, m
  double press_depth_m = 0.02;         ///< swings aim this far below the expected foothold, m
  double descend_speed_mps = 0.1;      ///< late contact: the foot keeps descending this fast, m/s
  double descend_depth_m = 0.15;       ///< ... at most this far below the expected foothold, m
  double blocked_contact_m = 0.05;     ///< a foot resting this far above its descent's end: contact
  double settle_s = 0.2;               ///< from contact to the first envelope force, s
  /// While pressing: CoM distance inside the other legs' triangle, nearest the probing foot, m.
  double probe_support_margin_m = 0.03;
  double leg_up_lift_m = 0.12;         ///< LEG_UP: foot this far above its nominal stance point, m
  double leg_up_duration_s = 0.4;      ///< time to lift it there, s
  double planning_timeout_s = 5.0;     ///< longest wait for the stride TO, s
  /// A stance foot that gave way, once back on its previous safe foothold, takes its turn again
  /// up to this many times per leg and stride; then (or with 0) the walk stops.
  int stance_collapse_retakes = 0;
};

/// Noise figures (standard deviations) of the base state Kalman filter
/// (estimation/base_state_estimator.h), section estimation.base_state. Project values for the
/// Aliengo's IMU and encoders at 250 Hz; each > 0.
struct BaseStateFilterConfig {
  double accel_noise_mps2 = 0.2;                  ///< IMU specific force, per axis, m/s^2
  double stance_foot_noise_m_per_sqrt_s = 0.002;  ///< stance foot random walk (slip)
  double swing_foot_noise_m_per_sqrt_s = 1.0;     ///< swing foot random walk
  double kinematics_noise_m = 0.003;              ///< foot position from kinematics, m
  double stance_velocity_noise_mps = 0.05;        ///< no-slip constraint of a stance foot, m/s
  double swing_velocity_noise_mps = 1e3;  ///< a swing foot's velocity carries no information
  double initial_position_sigma_m = 0.01;
  double initial_velocity_sigma_mps = 0.05;
  double max_dt_s = 0.05;  ///< a longer gap between samples is treated as this, s
};

/// The gyro bias learned from the IMU's attitude (estimation/gyro_bias.h).
struct GyroBiasConfig {
  double window_s = 2.0;  ///< the attitude is compared with the integrated rate over this, s
  double gain = 0.2;      ///< share of each window's residual taken into the bias, [0, 1]
};

struct EstimationConfig {
  double contact_force_threshold_n = 30.0;  ///< normal force that counts as contact
  int contact_samples = 3;                  ///< successive samples over the threshold
  double momentum_observer_gain = 50.0;     ///< 1/s
  BaseStateFilterConfig base_state;
  GyroBiasConfig gyro_bias;
};

struct WbcConfig {
  std::array<double, 3> kp_linear{};   ///< N/m, base position error (x, y, z)
  std::array<double, 3> kd_linear{};   ///< N s/m
  std::array<double, 3> kp_angular{};  ///< N m/rad, base orientation error (roll, pitch, yaw)
  std::array<double, 3> kd_angular{};  ///< N m s/rad
  std::array<double, 3> kp_swing{};    ///< N/m, swing foot Cartesian impedance
  std::array<double, 3> kd_swing{};    ///< N s/m
  double min_normal_force_n = 5.0;     ///< lower bound of f_n in the force-distribution QP
  double max_normal_force_n = 400.0;   ///< upper bound of f_n
  double force_bias_weight = 1e-3;     ///< weight of the MPC reference forces as the QP's bias, > 0
  /// Weight of the probing foot's MPC force while it presses an envelope force, >= 0 (added to
  /// force_bias_weight for that foot only), so that the force really reaches the ground.
  double probing_force_weight = 1.0;
  double friction_coefficient = 0.5;
  /// Weights S of the wrench error in the QP: force (x, y, z), torque (x, y, z); each > 0.
  std::array<double, 6> wrench_weights{1.0, 1.0, 1.0, 10.0, 10.0, 10.0};
  /// Subtract the momentum observer's external wrench from the desired wrench.
  bool compensate_disturbance = true;
  /// Magnitude limits of the compensated external force (N) and torque (N m), > 0.
  double max_compensated_force_n = 150.0;
  double max_compensated_torque_nm = 40.0;
  double torque_limit_fraction = 1.0;  ///< share of each joint's URDF effort used, (0, 1]
  /// A stance foot moving faster than this (estimated, in W) has lost its ground: its leg gets
  /// the swing damping towards zero foot velocity instead of its contact force, m/s, (0, 10].
  double stance_release_speed_mps = 1.0;
};

/// The WBC's balance modes (wbc/balance_modes.h), section `balance`: the three-leg stance with
/// one foot lifted. The stand height is gait.nominal_height_m.
struct BalanceConfig {
  double com_margin_m = 0.05;        ///< CoM distance inside the support triangle, m, >= 0
  double shift_duration_s = 1.0;     ///< CoM shift into / out of the triangle, s, > 0
  double unload_duration_s = 0.3;    ///< leg's normal force ramped to zero, s, > 0
  double lift_height_m = 0.08;       ///< foot raised this far above its lift-off point, m, > 0
  double lift_duration_s = 0.5;      ///< s, > 0
  double lower_duration_s = 0.6;     ///< from the hold down to press_depth_m below lift-off, > 0
  double press_depth_m = 0.02;       ///< how far below the lift-off point the descent aims, >= 0
  double reload_duration_s = 0.12;   ///< s, > 0
  double reload_force_n = 60.0;      ///< press force of the put-down foot, N, > 0
  double height_change_duration_s = 1.0;  ///< stand height transition when balancing starts, > 0
};

struct StandUpConfig {
  double duration_s = 2.0;  ///< joint-PD interpolation from the measured to the nominal pose
  double kp = 80.0;         ///< N m/rad
  double kd = 2.0;          ///< N m s/rad
  double damping_kd = 2.0;  ///< damping mode, N m s/rad
};

/// Elevation maps as the controller takes them (section terrain.map): from the simulator's ray
/// caster or, on the robot, from DDS (daemon/map_intake.h). A value.
struct TerrainMapConfig {
  std::string frame = "odom";     ///< the frame every map must be in (the odometry frame W)
  double max_age_s = 0.5;         ///< older maps are refused on arrival and unused by the VFA, s
  double max_future_s = 0.1;      ///< maps stamped further ahead of the daemon's clock: refused, s
  double min_resolution_m = 0.005;  ///< cell edge range, m
  double max_resolution_m = 0.2;
  double max_abs_height_m = 100.0;  ///< |height| bound of a known cell, m
};

/// The Visual Foothold Adaptation (terrain/vfa.h), section terrain.vfa; the leg's longest reach
/// is probing.max_leg_extension_m, the swing apex gait.step_height_m. A value.
struct VfaConfig {
  bool enabled = true;               ///< false: every walk is blind
  int window_cells = 15;             ///< foothold height map cells per side (odd)
  double max_height_stddev_m = 0.02;
  double edge_radius_m = 0.05;
  double edge_height_m = 0.03;
  double roughness_radius_m = 0.04;
  double max_roughness_m = 0.02;
  double max_slope_rad = 0.35;
  double min_leg_extension_m = 0.15;
  double shin_radius_m = 0.02;
  double swing_tolerance_m = 0.01;
};

struct TerrainConfig {
  TerrainMapConfig map;
  VfaConfig vfa;
};

/// Number of shooting intervals over the MPC horizon: ceil(horizon / dt - 1e-9), the last one
/// shorter when dt does not divide the horizon: 1.0 s / 0.015 s -> 67
/// intervals, 66 of 0.015 s and a last one of 0.010 s. Precondition: horizon_s >= dt_s > 0.
inline int CalcMpcIntervalCount(const MpcConfig& mpc) {
  return static_cast<int>(std::ceil(mpc.horizon_s / mpc.dt_s - 1e-9));
}

/// The whole controller configuration: a value.
struct ControllerConfig {
  std::filesystem::path source_file;  ///< the YAML file this was loaded from (for messages)
  LoopConfig loops;
  GaitConfig gait;
  MpcConfig mpc;
  ProbingConfig probing;
  EstimationConfig estimation;
  WbcConfig wbc;
  BalanceConfig balance;
  StandUpConfig stand_up;
  TerrainConfig terrain;
};

}  // namespace surefoot::config
