#include "estimation/base_state_estimator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "model/algorithms.h"

namespace surefoot::estimation {
namespace {

constexpr int kMeasurements = 24;  // 4 x foot position, 4 x foot velocity
using MeasurementVector = Eigen::Matrix<double, kMeasurements, 1>;

void Require(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "base state estimator: " << field << " = " << value << " is out of range (allowed > 0)";
  throw std::invalid_argument(message.str());
}

}  // namespace

void Validate(const config::BaseStateFilterConfig& s) {
  Require(s.accel_noise_mps2, "accel_noise_mps2");
  Require(s.stance_foot_noise_m_per_sqrt_s, "stance_foot_noise_m_per_sqrt_s");
  Require(s.swing_foot_noise_m_per_sqrt_s, "swing_foot_noise_m_per_sqrt_s");
  Require(s.kinematics_noise_m, "kinematics_noise_m");
  Require(s.stance_velocity_noise_mps, "stance_velocity_noise_mps");
  Require(s.swing_velocity_noise_mps, "swing_velocity_noise_mps");
  Require(s.initial_position_sigma_m, "initial_position_sigma_m");
  Require(s.initial_velocity_sigma_mps, "initial_velocity_sigma_mps");
  Require(s.max_dt_s, "max_dt_s");
}

BaseStateEstimator::BaseStateEstimator(const model::RobotModel& model,
                                       const config::BaseStateFilterConfig& settings)
    : model_(&model), settings_(settings) {
  Validate(settings_);
}

void BaseStateEstimator::Reset(const model::Vector3& p_WB, const model::Matrix3& R_WB,
                               const model::Vector12& q) {
  x_.setZero();
  x_.head<3>() = p_WB;
  P_.setZero();
  const double sp = settings_.initial_position_sigma_m;
  const double sv = settings_.initial_velocity_sigma_mps;
  P_.block<3, 3>(0, 0).diagonal().setConstant(sp * sp);
  P_.block<3, 3>(3, 3).diagonal().setConstant(sv * sv);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const model::Vector3 p_BF =
        model::CalcLegFootPosition(*model_, leg, q.segment<3>(model::kJointsPerLeg * leg));
    x_.segment<3>(6 + 3 * leg) = p_WB + R_WB * p_BF;
    P_.block<3, 3>(6 + 3 * leg, 6 + 3 * leg).diagonal().setConstant(sp * sp);
  }
  Publish(R_WB, model::Vector3::Zero(), model::Vector12::Zero());
}

void BaseStateEstimator::Update(double dt_s, const model::Matrix3& R_WB, const model::Vector3& w_B,
                                const model::Vector3& f_B, const model::Vector12& q,
                                const model::Vector12& qd,
                                const std::array<bool, model::kNumLegs>& stance) {
  const double dt = std::clamp(dt_s, 1e-6, settings_.max_dt_s);

  // Predict: constant acceleration over the cycle, feet still.
  const model::Vector3 a_W = R_WB * f_B + model::kGravity_W;
  x_.head<3>() += dt * x_.segment<3>(3) + 0.5 * dt * dt * a_W;
  x_.segment<3>(3) += dt * a_W;
  // P = F P F^T + Q with F = [I dt I 0; 0 I 0; 0 0 I], applied to blocks.
  P_.middleRows<3>(0) += dt * P_.middleRows<3>(3);
  P_.middleCols<3>(0) += dt * P_.middleCols<3>(3);
  const double qa = settings_.accel_noise_mps2 * settings_.accel_noise_mps2;
  P_.block<3, 3>(0, 0).diagonal().array() += 0.25 * dt * dt * dt * dt * qa;
  P_.block<3, 3>(3, 3).diagonal().array() += dt * dt * qa;
  P_.block<3, 3>(0, 3).diagonal().array() += 0.5 * dt * dt * dt * qa;
  P_.block<3, 3>(3, 0).diagonal().array() += 0.5 * dt * dt * dt * qa;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const double s = stance[static_cast<std::size_t>(leg)] ? settings_.stance_foot_noise_m_per_sqrt_s
                                                            : settings_.swing_foot_noise_m_per_sqrt_s;
    P_.block<3, 3>(6 + 3 * leg, 6 + 3 * leg).diagonal().array() += dt * s * s;
  }

  // Measurements: z = H x + noise; rows 0..11 foot positions relative to the base, rows 12..23
  // base velocity from each foot (the stance constraint).
  MeasurementVector z;
  MeasurementVector r_diag;
  Eigen::Matrix<double, kMeasurements, kStates> H = Eigen::Matrix<double, kMeasurements, kStates>::Zero();
  const double rk = settings_.kinematics_noise_m * settings_.kinematics_noise_m;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const bool in_stance = stance[static_cast<std::size_t>(leg)];
    const model::Vector3 q_leg = q.segment<3>(model::kJointsPerLeg * leg);
    const model::Vector3 p_BF = model::CalcLegFootPosition(*model_, leg, q_leg);
    const model::Matrix3 J_BF = model::CalcLegJacobian(*model_, leg, q_leg);
    z.segment<3>(3 * leg) = R_WB * p_BF;
    H.block<3, 3>(3 * leg, 0) = -model::Matrix3::Identity();
    H.block<3, 3>(3 * leg, 6 + 3 * leg) = model::Matrix3::Identity();
    r_diag.segment<3>(3 * leg).setConstant(rk);
    z.segment<3>(12 + 3 * leg) =
        -R_WB * (w_B.cross(p_BF) + J_BF * qd.segment<3>(model::kJointsPerLeg * leg));
    H.block<3, 3>(12 + 3 * leg, 3) = model::Matrix3::Identity();
    const double sv = in_stance ? settings_.stance_velocity_noise_mps : settings_.swing_velocity_noise_mps;
    r_diag.segment<3>(12 + 3 * leg).setConstant(sv * sv);
  }
  const MeasurementVector innovation = z - H * x_;
  const Eigen::Matrix<double, kStates, kMeasurements> PHt = P_ * H.transpose();
  Eigen::Matrix<double, kMeasurements, kMeasurements> S = H * PHt;
  S.diagonal() += r_diag;
  const Eigen::LLT<Eigen::Matrix<double, kMeasurements, kMeasurements>> llt(S);
  // K = P H^T S^-1, computed as (S^-1 (P H^T)^T)^T since S is symmetric.
  const Eigen::Matrix<double, kMeasurements, kStates> Kt = llt.solve(PHt.transpose());
  x_ += Kt.transpose() * innovation;
  // Joseph form keeps P symmetric positive definite: P = (I - K H) P (I - K H)^T + K R K^T.
  const StateMatrix I_KH = StateMatrix::Identity() - Kt.transpose() * H;
  StateMatrix P_new = I_KH * P_ * I_KH.transpose();
  P_new.noalias() += Kt.transpose() * r_diag.asDiagonal() * Kt;
  P_ = 0.5 * (P_new + P_new.transpose());

  Publish(R_WB, w_B, qd);
}

void BaseStateEstimator::Publish(const model::Matrix3& R_WB, const model::Vector3& w_B,
                                 const model::Vector12& qd) {
  state_.X_WB.linear() = R_WB;
  state_.X_WB.translation() = x_.head<3>();
  state_.v_WB = x_.segment<3>(3);
  state_.w_B = w_B;
  state_.w_WB = R_WB * w_B;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    state_.p_WF[static_cast<std::size_t>(leg)] = x_.segment<3>(6 + 3 * leg);
  }
  state_.v.head<3>() = R_WB.transpose() * state_.v_WB;
  state_.v.segment<3>(3) = w_B;
  state_.v.tail<12>() = qd;
}

}  // namespace surefoot::estimation
