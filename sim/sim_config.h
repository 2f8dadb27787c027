#pragma once
/// @file
/// The simulator's settings (config/sim.yaml): physics, contacts, motors, sensors, the simulated
/// hardware's lifecycle and how a run is judged. Every key is documented in config/sim.yaml and
/// every key is optional there (the defaults below apply); LoadSimConfig refuses unknown keys,
/// wrong types and out-of-range values with the file, line, key, value and allowed range.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "model/robot_model.h"
#include "sim/motor_model.h"
#include "sim/sensors.h"
#include "sim/sim_hardware.h"
#include "sim/world.h"

namespace surefoot::sim {

/// How a run is judged (metrics.json, sim/run_judge.h): a value. Each figure's reason is given
/// beside its key in config/sim.yaml.
struct EvaluationConfig {
  double fall_min_height_m = 0.15;  ///< trunk origin below this above the nominal terrain: fallen
  double fall_max_tilt_deg = 60.0;  ///< trunk z axis further than this from vertical: fallen
  /// The trunk or a thigh rests on the terrain (a fall) when the upward terrain force on it,
  /// low-pass filtered with fall_rest_time_constant_s, exceeds this share of the robot's weight.
  double fall_rest_weight_share = 0.2;
  double fall_rest_time_constant_s = 0.25;  ///< s, of that filter
  double trap_min_force_n = 1.0;  ///< N a plank must push a leg down with (PlankOnLeg) to trap it
  /// s: a contact or trap that ends and starts again within this is one episode
  double episode_merge_gap_s = 0.1;
  bool stop_on_fall = true;  ///< end the run at the first fall
};

/// Everything config/sim.yaml holds: a value.
struct SimConfig {
  WorldConfig world;
  /// Per joint type (hip, thigh, calf); every leg gets the same. Their torque_limit_nm is
  /// replaced by the URDF's effort limit unless `torque_limits` sets one.
  std::array<MotorParams, model::kJointsPerLeg> motors{};
  std::array<std::optional<double>, model::kJointsPerLeg> torque_limits{};
  SensorConfig sensors;
  double activate_kp_nm_per_rad = 0.0;
  double deactivate_damping_s = 0.5;
  double max_temperature_c = 90.0;
  EvaluationConfig evaluation;
};

/// Reads and validates config/sim.yaml (or another file of that form). Throws
/// config::ConfigError (file:line: key: problem: got value, allowed range).
SimConfig LoadSimConfig(const std::filesystem::path& path);

/// The same from YAML text; `source` names it in messages.
SimConfig ParseSimConfig(std::string_view yaml, const std::string& source);

/// The defaults, as if from an empty file.
SimConfig DefaultSimConfig();

/// SimHardware's configuration for `model`: the motors of each joint type on every leg, with the
/// URDF's effort as torque limit unless the file set one.
SimHardwareConfig MakeSimHardwareConfig(const SimConfig& config, const model::RobotModel& model);

}  // namespace surefoot::sim
