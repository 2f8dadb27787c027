#include "sim/sim_config.h"

#include <chrono>
#include <cmath>

#include "config/yaml_reader.h"

namespace surefoot::sim {
namespace {

using config::Range;
using config::YamlMap;

constexpr Range kNonNegative{.min = 0.0};
constexpr Range kPositive{.min = 0.0, .min_exclusive = true};

void ReadContact(const YamlMap& map, ContactParams* contact) {
  contact->friction = map.GetDouble("friction", {0.0, 10.0}, contact->friction);
  contact->stiffness_n_per_m =
      map.GetDouble("stiffness_n_per_m", {.min = 1e2, .max = 1e9}, contact->stiffness_n_per_m);
  contact->damping_n_s_per_m =
      map.GetDouble("damping_n_s_per_m", {0.0, 1e7}, contact->damping_n_s_per_m);
}

void ReadWorld(const YamlMap& map, WorldConfig* world) {
  const double dt = map.GetDouble("time_step_s", {1e-4, 1e-2},
                                  std::chrono::duration<double>(world->time_step).count());
  world->time_step = std::chrono::nanoseconds(std::llround(dt * 1e9));
  world->quick_step = map.GetBool("quick_step", world->quick_step);
  world->solver_iterations = map.GetInt("solver_iterations", 1, 1000, world->solver_iterations);
  world->gravity_mps2 = map.GetDouble("gravity_mps2", {0.0, 20.0}, world->gravity_mps2);
  world->max_contacts_per_pair =
      map.GetInt("max_contacts_per_pair", 1, 64, world->max_contacts_per_pair);
  world->self_collision = map.GetBool("self_collision", world->self_collision);
  if (std::optional<YamlMap> contact = map.FindMap("foot_contact"))
    ReadContact(*contact, &world->contact);
}

void ReadMotor(const YamlMap& map, MotorParams* motor, std::optional<double>* torque_limit) {
  if (map.Has("torque_limit_nm")) {
    *torque_limit =
        map.GetDouble("torque_limit_nm", {.min = 0.0, .max = 1000.0, .min_exclusive = true});
  }
  motor->no_load_speed_radps =
      map.GetDouble("no_load_speed_radps", {.min = 0.0, .max = 1000.0, .min_exclusive = true},
                    motor->no_load_speed_radps);
  motor->full_torque_speed_radps =
      map.GetDouble("full_torque_speed_radps",
                    {.min = 0.0, .max = motor->no_load_speed_radps, .max_exclusive = true},
                    motor->full_torque_speed_radps);
  motor->viscous_damping_nm_s =
      map.GetDouble("viscous_damping_nm_s", {0.0, 100.0}, motor->viscous_damping_nm_s);
  motor->coulomb_friction_nm =
      map.GetDouble("coulomb_friction_nm", {0.0, 100.0}, motor->coulomb_friction_nm);
  motor->damping_kd_nm_s = map.GetDouble("damping_kd_nm_s", {0.0, 100.0}, motor->damping_kd_nm_s);
}

void ReadSensors(const YamlMap& map, SensorConfig* s) {
  s->position_range_rad =
      map.GetDouble("position_range_rad", {.min = 0.0, .max = 1000.0, .min_exclusive = true},
                    s->position_range_rad);
  s->position_bits = map.GetInt("position_bits", 2, 32, s->position_bits);
  s->position_noise_rad = map.GetDouble("position_noise_rad", {0.0, 1.0}, s->position_noise_rad);
  s->velocity_range_radps =
      map.GetDouble("velocity_range_radps", {.min = 0.0, .max = 10000.0, .min_exclusive = true},
                    s->velocity_range_radps);
  s->velocity_bits = map.GetInt("velocity_bits", 2, 32, s->velocity_bits);
  s->velocity_noise_radps =
      map.GetDouble("velocity_noise_radps", {0.0, 10.0}, s->velocity_noise_radps);
  s->torque_range_nm = map.GetDouble(
      "torque_range_nm", {.min = 0.0, .max = 10000.0, .min_exclusive = true}, s->torque_range_nm);
  s->torque_bits = map.GetInt("torque_bits", 2, 32, s->torque_bits);
  s->torque_noise_nm = map.GetDouble("torque_noise_nm", {0.0, 100.0}, s->torque_noise_nm);
  s->ambient_temperature_c =
      map.GetDouble("ambient_temperature_c", {-40.0, 80.0}, s->ambient_temperature_c);
  s->temperature_rise_c_per_nm2 =
      map.GetDouble("temperature_rise_c_per_nm2", {0.0, 10.0}, s->temperature_rise_c_per_nm2);
  s->temperature_time_constant_s =
      map.GetDouble("temperature_time_constant_s", {.min = 0.0, .max = 1e5, .min_exclusive = true},
                    s->temperature_time_constant_s);
  s->orientation_noise_rad =
      map.GetDouble("orientation_noise_rad", {0.0, 1.0}, s->orientation_noise_rad);
  s->gyro_noise_radps = map.GetDouble("gyro_noise_radps", {0.0, 10.0}, s->gyro_noise_radps);
  s->gyro_bias_radps = map.GetDouble("gyro_bias_radps", {0.0, 10.0}, s->gyro_bias_radps);
  s->accel_noise_mps2 = map.GetDouble("accel_noise_mps2", {0.0, 100.0}, s->accel_noise_mps2);
  s->accel_bias_mps2 = map.GetDouble("accel_bias_mps2", {0.0, 100.0}, s->accel_bias_mps2);
}

SimConfig Read(const YamlMap& root) {
  SimConfig config = DefaultSimConfig();
  if (std::optional<YamlMap> world = root.FindMap("world")) ReadWorld(*world, &config.world);
  if (std::optional<YamlMap> motors = root.FindMap("motors")) {
    const char* types[] = {"hip", "thigh", "calf"};
    for (std::size_t i = 0; i < config.motors.size(); ++i) {
      if (std::optional<YamlMap> motor = motors->FindMap(types[i])) {
        ReadMotor(*motor, &config.motors[i], &config.torque_limits[i]);
      }
    }
  }
  if (std::optional<YamlMap> sensors = root.FindMap("sensors"))
    ReadSensors(*sensors, &config.sensors);
  if (std::optional<YamlMap> hardware = root.FindMap("hardware")) {
    config.activate_kp_nm_per_rad =
        hardware->GetDouble("activate_kp_nm_per_rad", {0.0, 500.0}, config.activate_kp_nm_per_rad);
    config.deactivate_damping_s =
        hardware->GetDouble("deactivate_damping_s", {0.0, 60.0}, config.deactivate_damping_s);
    config.max_temperature_c =
        hardware->GetDouble("max_temperature_c", {0.0, 200.0}, config.max_temperature_c);
  }
  if (std::optional<YamlMap> evaluation = root.FindMap("evaluation")) {
    EvaluationConfig& e = config.evaluation;
    e.fall_min_height_m =
        evaluation->GetDouble("fall_min_height_m", {0.0, 2.0}, e.fall_min_height_m);
    e.fall_max_tilt_deg = evaluation->GetDouble("fall_max_tilt_deg",
                                                {.min = 0.0, .max = 180.0, .min_exclusive = true},
                                                e.fall_max_tilt_deg);
    e.fall_rest_weight_share =
        evaluation->GetDouble("fall_rest_weight_share",
                              {.min = 0.0, .max = 1.0, .min_exclusive = true},
                              e.fall_rest_weight_share);
    e.fall_rest_time_constant_s =
        evaluation->GetDouble("fall_rest_time_constant_s",
                              {.min = 0.0, .max = 10.0, .min_exclusive = true},
                              e.fall_rest_time_constant_s);
    e.trap_min_force_n = evaluation->GetDouble(
        "trap_min_force_n", {.min = 0.0, .max = 1000.0, .min_exclusive = true}, e.trap_min_force_n);
    e.episode_merge_gap_s =
        evaluation->GetDouble("episode_merge_gap_s", {0.0, 10.0}, e.episode_merge_gap_s);
    e.stop_on_fall = evaluation->GetBool("stop_on_fall", e.stop_on_fall);
  }
  root.Finish();
  return config;
}

}  // namespace

SimConfig DefaultSimConfig() {
  SimConfig config;
  // Unitree publishes no motor curve. Assumed: full torque up to half the URDF velocity limit
  // (hip, thigh 20 rad/s; calf 15.89 rad/s), none at 1.5 times it.
  for (std::size_t i = 0; i < 2; ++i) {
    config.motors[i].full_torque_speed_radps = 10.0;
    config.motors[i].no_load_speed_radps = 30.0;
  }
  config.motors[2].full_torque_speed_radps = 8.0;
  config.motors[2].no_load_speed_radps = 24.0;
  return config;
}

SimConfig LoadSimConfig(const std::filesystem::path& path) {
  return Read(config::LoadYamlFile(path));
}

SimConfig ParseSimConfig(std::string_view yaml, const std::string& source) {
  return Read(config::ParseYaml(yaml, source));
}

SimHardwareConfig MakeSimHardwareConfig(const SimConfig& config, const model::RobotModel& model) {
  SimHardwareConfig hardware;
  for (int j = 0; j < model::kNumJoints; ++j) {
    const auto type = static_cast<std::size_t>(j % model::kJointsPerLeg);
    MotorParams& motor = hardware.motors[static_cast<std::size_t>(j)];
    motor = config.motors[type];
    motor.torque_limit_nm = config.torque_limits[type].value_or(model.joint_limits(j).effort);
  }
  hardware.sensors = config.sensors;
  hardware.activate_kp_nm_per_rad = config.activate_kp_nm_per_rad;
  hardware.deactivate_damping =
      std::chrono::nanoseconds(std::llround(config.deactivate_damping_s * 1e9));
  hardware.max_temperature_c = config.max_temperature_c;
  return hardware;
}

}  // namespace surefoot::sim
