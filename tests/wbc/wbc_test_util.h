#pragma once
// Synthetic states for the WBC and estimation unit tests: the Aliengo standing at the nominal
// stance on flat ground, as the Estimator would report it.

#include "config/config_loader.h"
#include "estimation/estimator.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"

namespace surefoot::wbc::testing {

using surefoot::testing::Aliengo;
/// The shipped config/controller.yaml (loaded once).
inline const config::ControllerConfig& ShippedConfig() {
  return surefoot::testing::ShippedControllerConfig();
}

/// The robot at rest at the nominal stance, base level at the standing height, feet on z = 0.
inline estimation::EstimatedState StandingState() {
  const model::RobotModel& model = Aliengo();
  estimation::EstimatedState state;
  state.q = model::NominalStanceJoints();
  state.base.X_WB.translation().z() = model::CalcStandingHeight(model, state.q);
  state.base.v.setZero();
  model::RobotData data(model);
  model::Configuration config{state.base.X_WB, state.q};
  model::CalcForwardKinematics(model, config, &data);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    state.p_WF[static_cast<std::size_t>(leg)] = data.p_WF[static_cast<std::size_t>(leg)];
    state.base.p_WF[static_cast<std::size_t>(leg)] = data.p_WF[static_cast<std::size_t>(leg)];
    state.in_contact[static_cast<std::size_t>(leg)] = true;
  }
  state.p_WCm = model::CalcCenterOfMass(model, &data);
  state.valid = true;
  return state;
}

}  // namespace surefoot::wbc::testing
