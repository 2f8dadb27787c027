#pragma once
/// @file
/// Loads and validates config/robot.yaml and config/controller.yaml (the keys, their units and
/// ranges are documented in those files). Every key is required; unknown keys, wrong types,
/// non-finite numbers, values out of range and inconsistent combinations are refused with a
/// ConfigError (config/yaml_reader.h) naming the file, line, key path, value and allowed range.
/// Not real-time: call at start-up.

#include <filesystem>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "config/yaml_reader.h"

namespace surefoot::config {

/// The joint names in Surefoot order (leg FR, FL, RR, RL; joint hip, thigh, calf), index
/// 3 * leg + joint: "FR_hip_joint", "FR_thigh_joint", "FR_calf_joint", "FL_hip_joint", ...
extern const std::array<const char*, kNumJoints> kJointNames;

/// Reads a robot description. Besides each key's range it checks: 12 joints named as in
/// kJointNames, in that order; lower < upper for every joint; bus and motor-model indices valid;
/// direction +1 or -1; motor ids unique on their bus and not the bus's host id; each joint's
/// position limits, velocity and torque limits inside its motor model's encodable ranges; bus
/// interfaces distinct; the IMU on a valid bus with an id no motor or host uses; the nominal
/// stance inside the joint limits. `urdf` is resolved relative to the folder of `file` and must
/// name an existing file (it is not parsed here).
/// @throws ConfigError on any of the above, or if the file is missing or is not valid YAML.
RobotConfig LoadRobotConfig(const std::filesystem::path& file);

/// Reads the controller parameters. Besides each key's range it checks: mpc_rate_hz <=
/// wbc_rate_hz; dt_s <= horizon_s, and at most 1000 MPC intervals (see CalcMpcIntervalCount for
/// how a horizon that dt does not divide is split); every barrier mu and delta > 0; WBC
/// min_normal_force_n < max_normal_force_n; each envelope force held at least one MPC period;
/// gait.nominal_height_m (the WBC stand's height) in (0.1, 0.7); balance.reload_force_n below
/// wbc.max_normal_force_n; estimation.base_state.max_dt_s at least one WBC period.
/// @throws ConfigError on any of the above, or if the file is missing or is not valid YAML.
ControllerConfig LoadControllerConfig(const std::filesystem::path& file);

/// Checks the two files against each other: the motors' reply timeout is shorter than one WBC
/// period, and the stand-up and damping joint gains fit every motor model's kp / kd range.
/// @throws ConfigError naming the offending file and key.
void CheckConfigsCompatible(const RobotConfig& robot, const ControllerConfig& controller);

}  // namespace surefoot::config
