#include "config/config_loader.h"

#include <algorithm>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace surefoot::config {

const std::array<const char*, kNumJoints> kJointNames = {
    "FR_hip_joint",   "FR_thigh_joint", "FR_calf_joint",  "FL_hip_joint",
    "FL_thigh_joint", "FL_calf_joint",  "RR_hip_joint",   "RR_thigh_joint",
    "RR_calf_joint",  "RL_hip_joint",   "RL_thigh_joint", "RL_calf_joint"};

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxCanId = 0x7FF;  // 11-bit standard identifiers
constexpr int kMaxMpcIntervals = 1000;

// (0, max]
Range Positive(double max) { return {.min = 0.0, .max = max, .min_exclusive = true}; }

// ---- robot ----

MotorModel ReadMotorModel(const YamlMap& m) {
  MotorModel model;
  model.name = m.GetString("name");
  // Each pair must be a proper interval; the protocol scales every field linearly over it.
  const auto read_pair = [&m](const char* min_key, const char* max_key, Range range, double& lo,
                              double& hi) {
    lo = m.GetDouble(min_key, range);
    hi = m.GetDouble(max_key, range);
    if (hi <= lo) {
      m.Fail(max_key, StrCat("not above ", min_key), FormatNumber(hi),
             StrCat("> ", FormatNumber(lo)));
    }
  };
  read_pair("p_min", "p_max", {-1000.0, 1000.0}, model.p_min, model.p_max);
  read_pair("v_min", "v_max", {-1000.0, 1000.0}, model.v_min, model.v_max);
  read_pair("kp_min", "kp_max", {0.0, 10000.0}, model.kp_min, model.kp_max);
  read_pair("kd_min", "kd_max", {0.0, 1000.0}, model.kd_min, model.kd_max);
  read_pair("t_min", "t_max", {-1000.0, 1000.0}, model.t_min, model.t_max);
  model.gear_ratio = m.GetDouble("gear_ratio", Positive(1000.0));
  return model;
}

BusConfig ReadBus(const YamlMap& m) {
  BusConfig bus;
  bus.interface = m.GetString("interface");
  // IFNAMSIZ is 16 including the terminating NUL.
  if (bus.interface.size() > 15) {
    m.Fail("interface", "name too long", bus.interface, "at most 15 characters");
  }
  bus.bitrate = m.GetInt("bitrate", 10000, 1000000);
  bus.host_id = m.GetInt("host_id", 0, kMaxCanId);
  return bus;
}

// The joint-side interval that a motor model's frame range [lo, hi] covers, for a quantity that
// the frame carries as joint_value * scale (scale includes the direction's sign).
std::pair<double, double> JointSide(double lo, double hi, double scale) {
  const double a = lo / scale;
  const double b = hi / scale;
  return {std::min(a, b), std::max(a, b)};
}

std::string Interval(std::pair<double, double> range) {
  return StrCat("[", FormatNumber(range.first), ", ", FormatNumber(range.second), "]");
}

JointConfig ReadJoint(const YamlMap& m, int index, const std::vector<BusConfig>& buses,
                      const std::vector<MotorModel>& models) {
  JointConfig joint;
  joint.name = m.GetString("name");
  if (joint.name != kJointNames[index]) {
    m.Fail("name", "not the joint of this position in Surefoot order", joint.name,
           StrCat(kJointNames[index], " (order FR, FL, RR, RL x hip, thigh, calf)"));
  }
  joint.lower = m.GetDouble("lower", {-kTwoPi, kTwoPi});
  joint.upper = m.GetDouble("upper", {-kTwoPi, kTwoPi});
  if (joint.upper <= joint.lower) {
    m.Fail("upper", "not above lower", FormatNumber(joint.upper),
           StrCat("> ", FormatNumber(joint.lower)));
  }
  joint.velocity_limit = m.GetDouble("velocity_limit", Positive(1000.0));
  joint.torque_limit = m.GetDouble("torque_limit", Positive(1000.0));
  joint.bus = m.GetInt("bus", 0, static_cast<int>(buses.size()) - 1);
  joint.motor_id = m.GetInt("motor_id", 1, kMaxCanId);
  const BusConfig& bus = buses[joint.bus];
  if (joint.motor_id == bus.host_id) {
    m.Fail(
        "motor_id",
        StrCat("equals the host id of bus ", std::to_string(joint.bus), " (", bus.interface, ")"),
        std::to_string(joint.motor_id),
        StrCat("an id in [1, 2047] other than ", std::to_string(bus.host_id)));
  }
  joint.direction = m.GetInt("direction", -1, 1);
  if (joint.direction == 0) m.Fail("direction", "not a sense", "0", "+1 or -1");
  joint.zero_offset = m.GetDouble("zero_offset", {-kTwoPi, kTwoPi});
  joint.motor_model = m.GetInt("motor_model", 0, static_cast<int>(models.size()) - 1);

  // The limits must be encodable in the motor's frames, else a command at the limit would
  // saturate (or wrap) in the protocol's fixed-point fields.
  const MotorModel& model = models[joint.motor_model];
  const double sign = joint.direction;
  const std::string of_model = StrCat(" of motor model '", model.name, "'");
  const auto position =
      JointSide(model.p_min, model.p_max, sign * model.gear_ratio);  // before the offset
  const std::pair<double, double> joint_position = {position.first + joint.zero_offset,
                                                    position.second + joint.zero_offset};
  const auto check_position = [&](const char* key, double q) {
    if (q < joint_position.first || q > joint_position.second) {
      m.Fail(key, StrCat("outside the position range", of_model), FormatNumber(q),
             StrCat(Interval(joint_position), " (after gear_ratio, direction and zero_offset)"));
    }
  };
  check_position("lower", joint.lower);
  check_position("upper", joint.upper);
  const auto velocity = JointSide(model.v_min, model.v_max, model.gear_ratio);
  const double max_velocity = std::min(-velocity.first, velocity.second);
  if (joint.velocity_limit > max_velocity) {
    m.Fail("velocity_limit", StrCat("outside the velocity range", of_model),
           FormatNumber(joint.velocity_limit), StrCat("<= ", FormatNumber(max_velocity)));
  }
  const auto torque = JointSide(model.t_min, model.t_max, 1.0 / model.gear_ratio);
  const double max_torque = std::min(-torque.first, torque.second);
  if (joint.torque_limit > max_torque) {
    m.Fail("torque_limit", StrCat("outside the torque range", of_model),
           FormatNumber(joint.torque_limit), StrCat("<= ", FormatNumber(max_torque)));
  }
  return joint;
}

}  // namespace

RobotConfig LoadRobotConfig(const std::filesystem::path& file) {
  const YamlMap root = LoadYamlFile(file);
  RobotConfig config;
  config.source_file = file;

  const std::filesystem::path urdf = root.GetString("urdf");
  config.urdf = std::filesystem::absolute(urdf.is_absolute() ? urdf : root.folder() / urdf)
                    .lexically_normal();
  if (!std::filesystem::is_regular_file(config.urdf)) {
    root.Fail("urdf", "file not found", config.urdf.string(),
              "an existing URDF file (a relative path starts at the YAML file's folder)");
  }

  std::set<std::string> model_names;
  for (const YamlMap& m : root.GetMapList("motor_models", 1, kNumJoints)) {
    config.motor_models.push_back(ReadMotorModel(m));
    if (!model_names.insert(config.motor_models.back().name).second) {
      m.Fail("name", "duplicate motor model name", config.motor_models.back().name,
             "a name not used by another motor model");
    }
  }

  std::set<std::string> interfaces;
  for (const YamlMap& m : root.GetMapList("buses", 1, kMaxBuses)) {
    config.buses.push_back(ReadBus(m));
    if (!interfaces.insert(config.buses.back().interface).second) {
      m.Fail("interface", "duplicate bus interface", config.buses.back().interface,
             "an interface not used by another bus");
    }
  }

  // (bus, motor id) -> joint index, to find two joints answering to the same id.
  std::map<std::pair<int, int>, int> ids;
  const std::vector<YamlMap> joints = root.GetMapList("joints", kNumJoints, kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    const YamlMap& m = joints[i];
    config.joints[i] = ReadJoint(m, i, config.buses, config.motor_models);
    const JointConfig& joint = config.joints[i];
    const auto [it, inserted] = ids.emplace(std::pair{joint.bus, joint.motor_id}, i);
    if (!inserted) {
      m.Fail("motor_id",
             StrCat("duplicate motor id on bus ", std::to_string(joint.bus), " (",
                    config.buses[joint.bus].interface, ")"),
             std::to_string(joint.motor_id),
             StrCat("an id not used by joints[", std::to_string(it->second), "] (",
                    config.joints[it->second].name, ")"));
    }
  }

  const YamlMap imu = root.GetMap("imu");
  config.imu.bus = imu.GetInt("bus", 0, static_cast<int>(config.buses.size()) - 1);
  config.imu.base_id = imu.GetInt("base_id", 0, kMaxCanId);
  const BusConfig& imu_bus = config.buses[config.imu.bus];
  if (config.imu.base_id == imu_bus.host_id) {
    imu.Fail("base_id", StrCat("equals the host id of bus ", std::to_string(config.imu.bus)),
             std::to_string(config.imu.base_id), "an id no motor or host on the bus uses");
  }
  if (const auto it = ids.find({config.imu.bus, config.imu.base_id}); it != ids.end()) {
    imu.Fail("base_id",
             StrCat("used by joints[", std::to_string(it->second), "] (",
                    config.joints[it->second].name, ") on the same bus"),
             std::to_string(config.imu.base_id), "an id no motor or host on the bus uses");
  }

  const auto stance = root.GetArrayList<3>("nominal_stance", kNumLegs, kNumLegs, {-kTwoPi, kTwoPi});
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int j = 0; j < 3; ++j) {
      const int index = 3 * leg + j;
      const double q = stance[leg][j];
      const JointConfig& joint = config.joints[index];
      if (q < joint.lower || q > joint.upper) {
        root.Fail(StrCat("nominal_stance[", std::to_string(leg), "][", std::to_string(j), "]"),
                  StrCat("outside the limits of ", joint.name), FormatNumber(q),
                  Interval({joint.lower, joint.upper}));
      }
      config.nominal_stance[index] = q;
    }
  }

  config.reply_timeout = std::chrono::milliseconds(root.GetInt("reply_timeout_ms", 1, 1000));
  config.max_missed_replies = root.GetInt("max_missed_replies", 1, 1000);
  root.Finish();
  return config;
}

// ---- controller ----

namespace {

BarrierParams ReadBarrier(const YamlMap& mpc, const char* key) {
  const YamlMap m = mpc.GetMap(key);
  return {.mu = m.GetDouble("mu", Positive(1e4)), .delta = m.GetDouble("delta", Positive(1e3))};
}

}  // namespace

ControllerConfig LoadControllerConfig(const std::filesystem::path& file) {
  const YamlMap root = LoadYamlFile(file);
  ControllerConfig c;
  c.source_file = file;

  const YamlMap loops = root.GetMap("loops");
  c.loops.wbc_rate_hz = loops.GetDouble("wbc_rate_hz", {10.0, 2000.0});
  c.loops.mpc_rate_hz = loops.GetDouble("mpc_rate_hz", Positive(1000.0));
  if (c.loops.mpc_rate_hz > c.loops.wbc_rate_hz) {
    loops.Fail("mpc_rate_hz", "faster than the WBC loop", FormatNumber(c.loops.mpc_rate_hz),
               StrCat("<= wbc_rate_hz = ", FormatNumber(c.loops.wbc_rate_hz)));
  }

  const YamlMap gait = root.GetMap("gait");
  c.gait.stride_duration_s = gait.GetDouble("stride_duration_s", Positive(60.0));
  c.gait.target_distance_m = gait.GetDouble("target_distance_m", Positive(0.5));
  c.gait.step_height_m = gait.GetDouble("step_height_m", Positive(0.3));
  c.gait.liftoff_velocity_mps = gait.GetDouble("liftoff_velocity_mps", {0.0, 2.0});
  c.gait.touchdown_velocity_mps = gait.GetDouble("touchdown_velocity_mps", {-2.0, 0.0});
  c.gait.nominal_height_m = gait.GetDouble("nominal_height_m", {0.1, 1.0});

  const YamlMap mpc = root.GetMap("mpc");
  c.mpc.horizon_s = mpc.GetDouble("horizon_s", Positive(10.0));
  c.mpc.dt_s = mpc.GetDouble("dt_s", Positive(0.1));
  if (c.mpc.dt_s > c.mpc.horizon_s) {
    mpc.Fail("dt_s", "longer than the horizon", FormatNumber(c.mpc.dt_s),
             StrCat("<= horizon_s = ", FormatNumber(c.mpc.horizon_s)));
  }
  if (CalcMpcIntervalCount(c.mpc) > kMaxMpcIntervals) {
    mpc.Fail("dt_s", "too many intervals over the horizon",
             StrCat(FormatNumber(c.mpc.dt_s), " (", std::to_string(CalcMpcIntervalCount(c.mpc)),
                    " intervals)"),
             StrCat(">= horizon_s / ", std::to_string(kMaxMpcIntervals)));
  }
  c.mpc.sqp_iterations = mpc.GetInt("sqp_iterations", 1, 50);
  c.mpc.sqp_threads = mpc.GetInt("sqp_threads", 1, 16);
  c.mpc.sqp_iterations_on_replan = mpc.GetInt("sqp_iterations_on_replan", 1, 50);
  c.mpc.friction_coefficient = mpc.GetDouble("friction_coefficient", Positive(2.0));
  c.mpc.support_polygon_margin_m = mpc.GetDouble("support_polygon_margin_m", {0.0, 0.2});
  c.mpc.max_normal_force_n = mpc.GetDouble("max_normal_force_n", Positive(5000.0));
  c.mpc.q_momentum = mpc.GetArray<6>("q_momentum", {0.0, 1e6});
  c.mpc.q_base = mpc.GetArray<6>("q_base", {0.0, 1e6});
  c.mpc.q_joint = mpc.GetDouble("q_joint", {0.0, 1e6});
  // R must be positive definite for the Riccati recursion.
  c.mpc.r_force = mpc.GetDouble("r_force", Positive(1e6));
  c.mpc.r_joint_velocity = mpc.GetDouble("r_joint_velocity", Positive(1e6));
  c.mpc.w_foot_position = mpc.GetDouble("w_foot_position", {0.0, 1e6});
  c.mpc.w_foot_velocity = mpc.GetDouble("w_foot_velocity", {0.0, 1e6});
  c.mpc.friction_cone = ReadBarrier(mpc, "friction_cone");
  c.mpc.foot_placement = ReadBarrier(mpc, "foot_placement");
  c.mpc.joint_position_limits = ReadBarrier(mpc, "joint_position_limits");
  c.mpc.joint_velocity_limits = ReadBarrier(mpc, "joint_velocity_limits");
  c.mpc.contact_force_limits = ReadBarrier(mpc, "contact_force_limits");
  c.mpc.support_polygon = ReadBarrier(mpc, "support_polygon");
  c.mpc.probing_force = ReadBarrier(mpc, "probing_force");

  const YamlMap probing = root.GetMap("probing");
  c.probing.envelope_hold_s = probing.GetDouble("envelope_hold_s", Positive(5.0));
  // Each envelope force must reach at least one MPC solve, or it would never be applied.
  const double mpc_period = 1.0 / c.loops.mpc_rate_hz;
  if (c.probing.envelope_hold_s < mpc_period) {
    probing.Fail("envelope_hold_s", "shorter than one MPC period",
                 FormatNumber(c.probing.envelope_hold_s),
                 StrCat(">= 1 / loops.mpc_rate_hz = ", FormatNumber(mpc_period)));
  }
  c.probing.alternative_footholds = probing.GetInt("alternative_footholds", 0, 10);
  c.probing.alternative_spacing_m = probing.GetDouble("alternative_spacing_m", Positive(0.5));
  c.probing.probe_around_points = probing.GetInt("probe_around_points", 0, 16);
  c.probing.probe_around_radius_m = probing.GetDouble("probe_around_radius_m", Positive(0.2));
  c.probing.collapse_displacement_m = probing.GetDouble("collapse_displacement_m", Positive(0.2));
  c.probing.max_leg_extension_m = probing.GetDouble("max_leg_extension_m", Positive(1.0));
  c.probing.shift_duration_s = probing.GetDouble("shift_duration_s", Positive(10.0));
  c.probing.support_margin_m = probing.GetDouble("support_margin_m", {0.0, 0.2});
  c.probing.trusted_load_factor = probing.GetDouble("trusted_load_factor", {0.0, 10.0});
  c.probing.swing_duration_s = probing.GetDouble("swing_duration_s", Positive(10.0));
  c.probing.around_swing_duration_s = probing.GetDouble("around_swing_duration_s", Positive(10.0));
  c.probing.around_step_height_m = probing.GetDouble("around_step_height_m", Positive(0.3));
  c.probing.press_depth_m = probing.GetDouble("press_depth_m", {0.0, 0.1});
  c.probing.descend_speed_mps = probing.GetDouble("descend_speed_mps", Positive(2.0));
  c.probing.descend_depth_m = probing.GetDouble("descend_depth_m", Positive(0.5));
  c.probing.blocked_contact_m = probing.GetDouble("blocked_contact_m", Positive(0.5));
  c.probing.settle_s = probing.GetDouble("settle_s", {0.0, 5.0});
  c.probing.probe_support_margin_m = probing.GetDouble("probe_support_margin_m", {0.0, 0.2});
  if (c.probing.probe_support_margin_m < c.mpc.support_polygon_margin_m) {
    probing.Fail("probe_support_margin_m", "inside the support polygon constraint's margin",
                 FormatNumber(c.probing.probe_support_margin_m),
                 StrCat(">= mpc.support_polygon_margin_m = ", FormatNumber(c.mpc.support_polygon_margin_m)));
  }
  c.probing.leg_up_lift_m = probing.GetDouble("leg_up_lift_m", Positive(0.3));
  c.probing.leg_up_duration_s = probing.GetDouble("leg_up_duration_s", Positive(10.0));
  c.probing.planning_timeout_s = probing.GetDouble("planning_timeout_s", Positive(60.0));
  c.probing.stance_collapse_retakes = probing.GetInt("stance_collapse_retakes", 0, 10);

  const YamlMap estimation = root.GetMap("estimation");
  c.estimation.contact_force_threshold_n =
      estimation.GetDouble("contact_force_threshold_n", Positive(1000.0));
  c.estimation.contact_samples = estimation.GetInt("contact_samples", 1, 100);
  c.estimation.momentum_observer_gain =
      estimation.GetDouble("momentum_observer_gain", Positive(1000.0));
  const YamlMap filter = estimation.GetMap("base_state");
  BaseStateFilterConfig& f = c.estimation.base_state;
  f.accel_noise_mps2 = filter.GetDouble("accel_noise_mps2", Positive(100.0));
  f.stance_foot_noise_m_per_sqrt_s =
      filter.GetDouble("stance_foot_noise_m_per_sqrt_s", Positive(10.0));
  f.swing_foot_noise_m_per_sqrt_s =
      filter.GetDouble("swing_foot_noise_m_per_sqrt_s", Positive(100.0));
  f.kinematics_noise_m = filter.GetDouble("kinematics_noise_m", Positive(1.0));
  f.stance_velocity_noise_mps = filter.GetDouble("stance_velocity_noise_mps", Positive(100.0));
  f.swing_velocity_noise_mps = filter.GetDouble("swing_velocity_noise_mps", Positive(1e6));
  f.initial_position_sigma_m = filter.GetDouble("initial_position_sigma_m", Positive(10.0));
  f.initial_velocity_sigma_mps = filter.GetDouble("initial_velocity_sigma_mps", Positive(10.0));
  f.max_dt_s = filter.GetDouble("max_dt_s", Positive(1.0));
  // A gap shorter than one rt period would shorten every prediction step.
  const double wbc_period = 1.0 / c.loops.wbc_rate_hz;
  if (f.max_dt_s < wbc_period) {
    filter.Fail("max_dt_s", "shorter than one WBC period", FormatNumber(f.max_dt_s),
                StrCat(">= 1 / loops.wbc_rate_hz = ", FormatNumber(wbc_period)));
  }

  const YamlMap gyro = estimation.GetMap("gyro_bias");
  c.estimation.gyro_bias.window_s = gyro.GetDouble("window_s", Positive(60.0));
  c.estimation.gyro_bias.gain = gyro.GetDouble("gain", {0.0, 1.0});

  const YamlMap wbc = root.GetMap("wbc");
  c.wbc.kp_linear = wbc.GetArray<3>("kp_linear", {0.0, 1e5});
  c.wbc.kd_linear = wbc.GetArray<3>("kd_linear", {0.0, 1e4});
  c.wbc.kp_angular = wbc.GetArray<3>("kp_angular", {0.0, 1e5});
  c.wbc.kd_angular = wbc.GetArray<3>("kd_angular", {0.0, 1e4});
  c.wbc.kp_swing = wbc.GetArray<3>("kp_swing", {0.0, 1e5});
  c.wbc.kd_swing = wbc.GetArray<3>("kd_swing", {0.0, 1e4});
  c.wbc.min_normal_force_n = wbc.GetDouble("min_normal_force_n", {0.0, 1000.0});
  c.wbc.max_normal_force_n = wbc.GetDouble("max_normal_force_n", Positive(5000.0));
  if (c.wbc.max_normal_force_n <= c.wbc.min_normal_force_n) {
    wbc.Fail("max_normal_force_n", "not above min_normal_force_n",
             FormatNumber(c.wbc.max_normal_force_n),
             StrCat("> ", FormatNumber(c.wbc.min_normal_force_n)));
  }
  // The bias term is what keeps the QP strictly convex when the wrench leaves a null space.
  c.wbc.force_bias_weight = wbc.GetDouble("force_bias_weight", Positive(1e6));
  c.wbc.probing_force_weight = wbc.GetDouble("probing_force_weight", {0.0, 1e6});
  c.wbc.friction_coefficient = wbc.GetDouble("friction_coefficient", Positive(2.0));
  c.wbc.wrench_weights = wbc.GetArray<6>("wrench_weights", Positive(1e6));
  c.wbc.compensate_disturbance = wbc.GetBool("compensate_disturbance");
  c.wbc.max_compensated_force_n = wbc.GetDouble("max_compensated_force_n", Positive(5000.0));
  c.wbc.max_compensated_torque_nm = wbc.GetDouble("max_compensated_torque_nm", Positive(1000.0));
  c.wbc.torque_limit_fraction = wbc.GetDouble("torque_limit_fraction", Positive(1.0));
  c.wbc.stance_release_speed_mps = wbc.GetDouble("stance_release_speed_mps", Positive(10.0));

  const YamlMap balance = root.GetMap("balance");
  // The stand holds gait.nominal_height_m; the modes accept (0.1, 0.7) (the legs reach 0.5 m).
  constexpr Range kStandHeight{.min = 0.1, .max = 0.7, .min_exclusive = true, .max_exclusive = true};
  if (!kStandHeight.Contains(c.gait.nominal_height_m)) {
    gait.Fail("nominal_height_m", "outside the WBC stand's height range",
              FormatNumber(c.gait.nominal_height_m), kStandHeight.ToString());
  }
  BalanceConfig& b = c.balance;
  b.com_margin_m = balance.GetDouble("com_margin_m", {0.0, 0.2});
  b.shift_duration_s = balance.GetDouble("shift_duration_s", Positive(10.0));
  b.unload_duration_s = balance.GetDouble("unload_duration_s", Positive(10.0));
  b.lift_height_m = balance.GetDouble("lift_height_m", Positive(0.3));
  b.lift_duration_s = balance.GetDouble("lift_duration_s", Positive(10.0));
  b.lower_duration_s = balance.GetDouble("lower_duration_s", Positive(10.0));
  b.press_depth_m = balance.GetDouble("press_depth_m", {0.0, 0.1});
  b.reload_duration_s = balance.GetDouble("reload_duration_s", Positive(10.0));
  b.reload_force_n = balance.GetDouble("reload_force_n", Positive(1000.0));
  if (b.reload_force_n >= c.wbc.max_normal_force_n) {
    balance.Fail("reload_force_n", "not below the WBC's normal-force limit",
                 FormatNumber(b.reload_force_n),
                 StrCat("< wbc.max_normal_force_n = ", FormatNumber(c.wbc.max_normal_force_n)));
  }
  b.height_change_duration_s = balance.GetDouble("height_change_duration_s", Positive(10.0));

  const YamlMap stand_up = root.GetMap("stand_up");
  c.stand_up.duration_s = stand_up.GetDouble("duration_s", Positive(60.0));
  c.stand_up.kp = stand_up.GetDouble("kp", {0.0, 1000.0});
  c.stand_up.kd = stand_up.GetDouble("kd", {0.0, 100.0});
  c.stand_up.damping_kd = stand_up.GetDouble("damping_kd", {0.0, 100.0});

  const YamlMap terrain = root.GetMap("terrain");
  const YamlMap map = terrain.GetMap("map");
  TerrainMapConfig& m = c.terrain.map;
  m.frame = map.GetString("frame");
  // A DDS map names its frame in a bounded string; the controller's copy holds 31 bytes.
  if (m.frame.size() > 31) map.Fail("frame", "not a frame name", m.frame, "1 to 31 characters");
  m.max_age_s = map.GetDouble("max_age_s", Positive(10.0));
  m.max_future_s = map.GetDouble("max_future_s", {0.0, 10.0});
  m.max_resolution_m = map.GetDouble("max_resolution_m", Positive(1.0));
  m.min_resolution_m = map.GetDouble(
      "min_resolution_m", {.min = 0.0, .max = m.max_resolution_m, .min_exclusive = true});
  m.max_abs_height_m = map.GetDouble("max_abs_height_m", Positive(1e4));
  const YamlMap vfa = terrain.GetMap("vfa");
  VfaConfig& v = c.terrain.vfa;
  v.enabled = vfa.GetBool("enabled");
  v.window_cells = vfa.GetInt("window_cells", 3, 31);
  if (v.window_cells % 2 == 0) {
    vfa.Fail("window_cells", "even (the reference needs a centre cell)",
             std::to_string(v.window_cells), "an odd integer in [3, 31]");
  }
  v.max_height_stddev_m = vfa.GetDouble("max_height_stddev_m", Positive(1.0));
  v.edge_radius_m = vfa.GetDouble("edge_radius_m", Positive(0.5));
  v.edge_height_m = vfa.GetDouble("edge_height_m", Positive(1.0));
  v.roughness_radius_m = vfa.GetDouble("roughness_radius_m", Positive(0.5));
  v.max_roughness_m = vfa.GetDouble("max_roughness_m", Positive(1.0));
  v.max_slope_rad = vfa.GetDouble("max_slope_rad", Positive(1.5));
  v.min_leg_extension_m = vfa.GetDouble(
      "min_leg_extension_m",
      {.min = 0.0, .max = c.probing.max_leg_extension_m, .max_exclusive = true});
  v.shin_radius_m = vfa.GetDouble("shin_radius_m", Positive(0.2));
  v.swing_tolerance_m = vfa.GetDouble("swing_tolerance_m", {0.0, 0.1});

  root.Finish();
  return c;
}

void CheckConfigsCompatible(const RobotConfig& robot, const ControllerConfig& controller) {
  const double wbc_period_ms = 1000.0 / controller.loops.wbc_rate_hz;
  if (static_cast<double>(robot.reply_timeout.count()) >= wbc_period_ms) {
    throw ConfigError(robot.source_file.string(), 0, "reply_timeout_ms",
                      "not shorter than one WBC period",
                      std::to_string(robot.reply_timeout.count()),
                      StrCat("< ", FormatNumber(wbc_period_ms), " (1000 / loops.wbc_rate_hz in ",
                             controller.source_file.string(), ")"));
  }
  // Joint-space gains reach the motors as frame gains kp / gear_ratio^2 (torque over angle).
  for (std::size_t i = 0; i < robot.motor_models.size(); ++i) {
    const MotorModel& model = robot.motor_models[i];
    const double scale = 1.0 / (model.gear_ratio * model.gear_ratio);
    const std::string where = StrCat(" (motor_models[", std::to_string(i), "] '", model.name,
                                     "' in ", robot.source_file.string(), ")");
    const auto check = [&](const char* key, double gain, double lo, double hi) {
      const double frame_gain = gain * scale;
      if (frame_gain < lo || frame_gain > hi) {
        throw ConfigError(controller.source_file.string(), 0, key,
                          "outside the gain range of a motor model", FormatNumber(gain),
                          StrCat(Interval({lo / scale, hi / scale}), where));
      }
    };
    check("stand_up.kp", controller.stand_up.kp, model.kp_min, model.kp_max);
    check("stand_up.kd", controller.stand_up.kd, model.kd_min, model.kd_max);
    check("stand_up.damping_kd", controller.stand_up.damping_kd, model.kd_min, model.kd_max);
  }
}

}  // namespace surefoot::config
