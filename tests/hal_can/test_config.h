#pragma once
// A robot configuration for the CAN tests: all twelve motors on one bus, ids 1..12, with mixed
// directions and zero offsets so that the mapping is visible.

#include <string>

#include "config/robot_config.h"

namespace surefoot::hal::can::testing {

inline config::MotorModel TestMotorModel() {
  config::MotorModel model;
  model.name = "test_mit";  // the reference's Mini Cheetah ranges
  return model;
}

inline config::RobotConfig OneBusConfig(const std::string& interface) {
  static const char* const kNames[] = {"hip", "thigh", "calf"};
  static const char* const kLegs[] = {"FR", "FL", "RR", "RL"};
  config::RobotConfig config;
  config.motor_models = {TestMotorModel()};
  config.buses.resize(1);
  config.buses[0].interface = interface;
  config.buses[0].host_id = 0;
  for (int j = 0; j < config::kNumJoints; ++j) {
    config::JointConfig& joint = config.joints[j];
    joint.name = std::string(kLegs[j / 3]) + "_" + kNames[j % 3] + "_joint";
    joint.lower = -1.0;
    joint.upper = 1.0;
    joint.bus = 0;
    joint.motor_id = j + 1;
    joint.direction = j % 2 == 0 ? 1 : -1;
    joint.zero_offset = 0.1 * (j % 3);
    joint.motor_model = 0;
  }
  config.imu.bus = 0;
  config.imu.base_id = 0x100;
  return config;
}

}  // namespace surefoot::hal::can::testing
