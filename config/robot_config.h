#pragma once
/// @file
/// The robot's description for the controller and the HAL (config/robot.yaml), as plain values.
/// Every field is documented, with its unit and allowed range, in config/robot.yaml and validated
/// by LoadRobotConfig (config/config_loader.h).

#include <array>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace surefoot::config {

inline constexpr int kNumJoints = 12;
inline constexpr int kNumLegs = 4;
inline constexpr int kMaxBuses = 8;  ///< buses a robot may have (one per leg by default)

/// Value ranges of the MIT motor protocol for one motor model (docs/can-motor-protocol.md §1.4).
struct MotorModel {
  std::string name;                     ///< e.g. "aliengo_hip_thigh"
  double p_min = -12.5, p_max = 12.5;   ///< rad
  double v_min = -65.0, v_max = 65.0;   ///< rad/s
  double kp_min = 0.0, kp_max = 500.0;  ///< N m/rad
  double kd_min = 0.0, kd_max = 5.0;    ///< N m s/rad
  double t_min = -18.0, t_max = 18.0;   ///< N m
  double gear_ratio = 1.0;              ///< joint-side values are reported (1 = joint side)
};

/// One joint as the controller and the bus see it.
struct JointConfig {
  std::string name;             ///< URDF joint name, e.g. "FR_hip_joint" (Surefoot order)
  double lower = 0.0;           ///< rad, position limit enforced by the controller
  double upper = 0.0;           ///< rad
  double velocity_limit = 0.0;  ///< rad/s
  double torque_limit = 0.0;    ///< N m
  int bus = 0;                  ///< index into RobotConfig::buses
  int motor_id = 1;             ///< CAN id of the motor on its bus (1..0x7FF, not the host id)
  int direction = 1;            ///< +1 or -1: motor sense relative to the URDF axis
  double zero_offset = 0.0;     ///< rad: joint angle = direction * motor angle + zero_offset
  int motor_model = 0;          ///< index into RobotConfig::motor_models
};

struct BusConfig {
  std::string interface;  ///< SocketCAN interface, e.g. "can0"
  int bitrate = 1000000;  ///< bit/s
  int host_id = 0;        ///< CAN id replies are sent to (CAN_MASTER)
};

struct ImuConfig {
  int bus = 0;          ///< bus carrying the IMU frames
  int base_id = 0x100;  ///< first of the IMU's CAN ids (see hal/can/README.md)
};

/// The robot configuration: a value.
struct RobotConfig {
  std::filesystem::path source_file;  ///< the YAML file this was loaded from (for messages)
  std::filesystem::path urdf;         ///< resolved relative to the YAML file's folder
  std::array<JointConfig, kNumJoints> joints;
  std::vector<BusConfig> buses;  ///< 1..kMaxBuses; one bus per leg by default
  std::vector<MotorModel> motor_models;
  ImuConfig imu;
  std::array<double, kNumJoints> nominal_stance{};  ///< rad, standing pose (hip, thigh, calf)*4
  std::chrono::milliseconds reply_timeout{2};       ///< a reply missing this long counts as missed
  int max_missed_replies = 5;  ///< successive misses on a joint that raise a fault
};

}  // namespace surefoot::config
