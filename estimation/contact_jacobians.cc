#include "estimation/contact_jacobians.h"

#include "model/spatial.h"

namespace surefoot::estimation {

void CalcContactJacobians(const model::RobotModel& model, const model::RobotData& data,
                          const model::Vector3& n_W,
                          std::array<model::Matrix3x18, model::kNumLegs>* J_WC) {
  const model::Vector3 d = -model.foot_radius() * n_W;
  const model::Matrix3 d_cross = model::spatial::Skew(d);
  const model::Matrix3& R_WB = data.X_WBody[0].linear();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    model::Matrix3x18 J_w = model::Matrix3x18::Zero();
    J_w.block<3, 3>(0, 3) = R_WB;  // base angular velocity is in B
    for (int j = 0; j < model::kJointsPerLeg; ++j) {
      const int body = model::BodyIndex(leg, j);
      J_w.col(6 + model::JointIndex(leg, j)) =
          data.X_WBody[static_cast<std::size_t>(body)].linear() * model.body(body).axis_J;
    }
    (*J_WC)[k] = data.J_WF[k];
    (*J_WC)[k].noalias() -= d_cross * J_w;
  }
}

}  // namespace surefoot::estimation
