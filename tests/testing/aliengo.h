#pragma once
// The Aliengo model from the shipped config/aliengo.urdf, loaded once per test binary: the one
// model loader of every rig and fixture (the YAML files: shipped_config.h).

#include <string>

#include "model/robot_model.h"

namespace surefoot::testing {

inline std::string AliengoUrdfPath() {
  return std::string(SUREFOOT_SOURCE_DIR) + "/config/aliengo.urdf";
}

inline const model::RobotModel& Aliengo() {
  static const model::RobotModel model = model::RobotModel::LoadFromFile(AliengoUrdfPath());
  return model;
}

}  // namespace surefoot::testing
