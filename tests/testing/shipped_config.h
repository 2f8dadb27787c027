#pragma once
// The shipped config/robot.yaml and config/controller.yaml, each loaded once per test binary.

#include "config/config_loader.h"

namespace surefoot::testing {

inline const config::RobotConfig& ShippedRobotConfig() {
  static const config::RobotConfig robot =
      config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  return robot;
}

inline const config::ControllerConfig& ShippedControllerConfig() {
  static const config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  return controller;
}

}  // namespace surefoot::testing
