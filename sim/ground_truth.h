#pragma once
/// @file
/// The simulated robot's ground truth: for evaluation and telemetry only, never fed to a
/// controller unless a run asks for it (`surefoot-sim run --truth-to-controller`). Plain values, no
/// simulator header, so that a controller may include it.

#include <array>

#include "model/robot_model.h"

namespace surefoot::sim {

/// The simulated robot's true state after a step: a value. Frames as in model/robot_model.h.
struct RobotTruth {
  model::Isometry3 X_WB = model::Isometry3::Identity();  ///< trunk (base) frame in W
  model::Vector3 v_WB = model::Vector3::Zero();          ///< velocity of the base origin, in W, m/s
  model::Vector3 w_WB = model::Vector3::Zero();          ///< angular velocity of B, in W, rad/s
  model::Vector3 a_WB = model::Vector3::Zero();  ///< acceleration of the base origin over the
                                                 ///< last step, in W, m/s^2 (gravity excluded)
  model::Vector12 q = model::Vector12::Zero();   ///< joint angles, rad (unwrapped)
  model::Vector12 qd = model::Vector12::Zero();  ///< joint rates, rad/s
  std::array<model::Vector3, model::kNumLegs> p_WF{};  ///< foot centres in W
  std::array<model::Vector3, model::kNumLegs> f_WF{};  ///< contact force on each foot, in W, N
  std::array<int, model::kNumLegs> foot_contacts{};    ///< contact points per foot
  model::Vector3 f_WTrunk = model::Vector3::Zero();    ///< contact force on the trunk box, in W
  int trunk_contacts = 0;
};

}  // namespace surefoot::sim
