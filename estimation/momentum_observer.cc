#include "estimation/momentum_observer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>


namespace surefoot::estimation {
namespace {

// A leg Jacobian block with |det| below this (m^3) is singular: its rows stay unattributed.
constexpr double kMinJacobianDeterminant = 1e-6;

}  // namespace

MomentumObserver::MomentumObserver(double gain_per_s) : gain_(gain_per_s) {
  if (!(std::isfinite(gain_) && gain_ > 0.0 && gain_ <= 1000.0)) {
    std::ostringstream message;
    message << "momentum observer: estimation.momentum_observer_gain = " << gain_
            << " is out of range (allowed (0, 1000])";
    throw std::invalid_argument(message.str());
  }
}

void MomentumObserver::Reset(const model::Matrix18& M, const model::Vector18& v) {
  M_previous_ = M;
  p_hat_.noalias() = M * v;
  r_.setZero();
  estimate_ = ExternalForceEstimate{};
  started_ = true;
}

void MomentumObserver::Update(double dt_s, const model::Matrix18& M, const model::Vector18& v,
                              const model::Vector18& h, const model::Vector12& tau,
                              const std::array<model::Matrix3x18, model::kNumLegs>& J_WF,
                              const model::Matrix3& R_WB,
                              const std::array<bool, model::kNumLegs>& stance) {
  if (!started_) {
    Reset(M, v);
    return;
  }
  // p_hat integrates S^T tau - h + r over the cycle, plus (M_k - M_k-1) v_k for Mdot v.
  model::Vector18 rate = r_ - h;
  rate.tail<12>() += tau;
  p_hat_ += dt_s * rate;
  p_hat_.noalias() += (M - M_previous_) * v;
  M_previous_ = M;
  r_ = gain_ * (M * v - p_hat_);

  model::Vector6 base = r_.head<6>();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const int first = 6 + model::kJointsPerLeg * leg;
    const model::Vector3 r_leg = r_.segment<3>(first);
    estimate_.f_WF[k].setZero();
    estimate_.tau_leg[k].setZero();
    if (!stance[k]) {
      estimate_.tau_leg[k] = r_leg;
      continue;
    }
    const model::Matrix3 J_leg = J_WF[k].block<3, 3>(0, first);
    if (std::abs(J_leg.determinant()) < kMinJacobianDeterminant) continue;
    estimate_.f_WF[k] = J_leg.transpose().inverse() * r_leg;
    base.noalias() -= J_WF[k].leftCols<6>().transpose() * estimate_.f_WF[k];
  }
  estimate_.wrench_B = base;
  estimate_.wrench_W.head<3>() = R_WB * base.head<3>();
  estimate_.wrench_W.tail<3>() = R_WB * base.tail<3>();
}

}  // namespace surefoot::estimation
