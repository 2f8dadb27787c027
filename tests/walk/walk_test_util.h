#pragma once
// Shared by the walk unit tests: the Aliengo models, the shipped controller.yaml, a standing
// state and an estimate that matches a state.

#include <cmath>

#include "config/config_loader.h"
#include "estimation/estimator.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "mpc/ocp/centroidal_model.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"

namespace surefoot::walk::testing {

inline const model::RobotModel& AliengoModel() { return surefoot::testing::Aliengo(); }

inline const mpc::CentroidalModel& AliengoCentroidal() {
  static const mpc::CentroidalModel model(AliengoModel(), model::NominalStanceJoints());
  return model;
}

inline const config::ControllerConfig& ShippedConfig() {
  return surefoot::testing::ShippedControllerConfig();
}

/// Standing level at the nominal joints with the feet on z = 0, at (x, y).
inline mpc::StateVector StandingState(double x = 0.0, double y = 0.0) {
  const model::Vector12 q = model::NominalStanceJoints();
  return AliengoCentroidal().MakeState(
      mpc::Vector3(x, y, model::CalcStandingHeight(AliengoModel(), q) - AliengoModel().foot_radius()),
      mpc::Vector3::Zero(), q);
}

/// An estimate at the pose and joints of x, with base twist (v_WB, w_WB) in W and joints still.
inline estimation::EstimatedState EstimateAt(const mpc::StateVector& x,
                                             const model::Vector3& v_WB = model::Vector3::Zero(),
                                             const model::Vector3& w_WB = model::Vector3::Zero()) {
  estimation::EstimatedState est;
  est.base.X_WB = model::Isometry3::Identity();
  est.base.X_WB.translation() = x.segment<3>(mpc::idx::kBasePosition);
  est.base.X_WB.linear() = mpc::CalcRotationFromZyx(x.segment<3>(mpc::idx::kBaseEuler));
  const model::Matrix3 R = est.base.X_WB.linear();
  est.base.v_WB = v_WB;
  est.base.w_WB = w_WB;
  est.base.w_B = R.transpose() * w_WB;
  est.base.v.setZero();
  est.base.v.segment<3>(0) = R.transpose() * v_WB;
  est.base.v.segment<3>(3) = est.base.w_B;
  est.q = x.segment<12>(mpc::idx::kJoints);
  est.valid = true;
  return est;
}

}  // namespace surefoot::walk::testing
