#pragma once
/// @file
/// Jacobians of the feet's contact points. A ground force acts where the foot sphere touches,
/// a foot radius below the sphere's centre along the surface normal, not at the centre that
/// RobotData::J_WF describes. With the centre's Jacobian a friction force f_t reads as an extra
/// moment radius * f_t (about 1 N m at 40 N): a few N of error in a contact-force estimate and in
/// the torques that are to realise a force. Measured in the simulator: the quasi-static estimate's
/// bias fell from about 4 N to 1-2 N per foot with these Jacobians.

#include <array>

#include "model/robot_model.h"

namespace surefoot::estimation {

/// J_c = J_F - [d]x J_w per leg (3x18, w.r.t. v as in model/robot_model.h, rows in W), with
/// d = -radius n_W and J_w the calf's angular-velocity Jacobian. Needs CalcForwardKinematics and
/// CalcFootJacobians on `data`; `n_W` unit. Real-time safe.
void CalcContactJacobians(const model::RobotModel& model, const model::RobotData& data,
                          const model::Vector3& n_W,
                          std::array<model::Matrix3x18, model::kNumLegs>* J_WC);

}  // namespace surefoot::estimation
