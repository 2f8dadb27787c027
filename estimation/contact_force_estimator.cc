#include "estimation/contact_force_estimator.h"

#include <cmath>

namespace surefoot::estimation {

void ContactForceEstimator::Update(const std::array<model::Matrix3x18, model::kNumLegs>& J_WF,
                                   const model::Vector18& h, const model::Vector12& tau) {
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const int first = model::kJointsPerLeg * leg;
    const model::Matrix3 J_leg = J_WF[k].block<3, 3>(0, 6 + first);
    const double det = J_leg.determinant();
    const model::Vector3 residual = tau.segment<3>(first) - h.segment<3>(6 + first);
    valid_[k] = std::abs(det) >= kMinJacobianDeterminant && residual.allFinite();
    f_WF_[k] = valid_[k] ? model::Vector3(-J_leg.transpose().inverse() * residual)
                         : model::Vector3::Zero();
  }
}

}  // namespace surefoot::estimation
