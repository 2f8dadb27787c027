#include "estimation/estimator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "estimation/contact_jacobians.h"
#include "model/algorithms.h"

namespace surefoot::estimation {

Estimator::Estimator(const model::RobotModel& model, const config::EstimationConfig& config,
                     const model::Vector3& g_W)
    : model_(model), g_W_(g_W), data_(model), detector_(config), filter_(model, config.base_state),
      observer_(config.momentum_observer_gain), gyro_bias_(config.gyro_bias) {}

bool Estimator::ReadMeasurement(const hal::RobotState& state) {
  bool finite = state.imu.valid;
  for (int j = 0; j < model::kNumJoints; ++j) {
    const hal::JointState& joint = state.joints[static_cast<std::size_t>(j)];
    estimate_.q[j] = joint.position;
    estimate_.qd[j] = joint.velocity;
    estimate_.tau[j] = joint.torque;
  }
  finite = finite && estimate_.q.allFinite() && estimate_.qd.allFinite() && estimate_.tau.allFinite();
  const auto& quat = state.imu.quaternion_WB;
  const Eigen::Quaterniond q_WB(quat[0], quat[1], quat[2], quat[3]);
  const model::Vector3 w_B(state.imu.gyro_B[0], state.imu.gyro_B[1], state.imu.gyro_B[2]);
  const model::Vector3 f_B(state.imu.accel_B[0], state.imu.accel_B[1], state.imu.accel_B[2]);
  finite = finite && q_WB.coeffs().allFinite() && q_WB.norm() > 0.5 && w_B.allFinite() &&
           f_B.allFinite();
  if (!finite) return false;
  R_WB_ = q_WB.normalized().toRotationMatrix();
  w_B_raw_ = w_B;
  w_B_ = w_B - gyro_bias_.bias();
  f_B_ = f_B;
  return true;
}

void Estimator::Reset(const hal::RobotState& state, bool standing) {
  estimate_ = EstimatedState{};
  estimate_.stamp = state.stamp;
  last_stamp_ = state.stamp;
  if (!ReadMeasurement(state)) {
    estimate_.valid = false;
    return;
  }
  gyro_bias_.Restart(R_WB_);
  double lowest = 0.0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const model::Vector3 p_BF =
        model::CalcLegFootPosition(model_, leg, estimate_.q.segment<3>(model::kJointsPerLeg * leg));
    const double z = (R_WB_ * p_BF).z();
    lowest = leg == 0 ? z : std::min(lowest, z);
  }
  filter_.Reset(model::Vector3(0.0, 0.0, -lowest + model_.foot_radius()), R_WB_, estimate_.q);
  detector_.Reset();
  surface_.Reset();
  if (standing) {
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      surface_.SetContact(leg, filter_.state().p_WF[static_cast<std::size_t>(leg)]);
    }
    surface_.Update();
  }
  model::Configuration config{filter_.state().X_WB, estimate_.q};
  model::CalcMassMatrix(model_, config, &data_);
  model::Vector18 v = model::Vector18::Zero();
  v.tail<12>() = estimate_.qd;
  observer_.Reset(data_.M, v);
  estimate_.base = filter_.state();
  estimate_.surface_normal_W = surface_.normal_W();
  estimate_.surface_point_W = surface_.point_W();
  estimate_.valid = true;
  // One update at the same instant completes the estimate (feet, CoM, forces) for a caller
  // that starts from it at once.
  std::array<bool, model::kNumLegs> stance{};
  stance.fill(standing);
  Update(state, stance);
}

const EstimatedState& Estimator::Update(const hal::RobotState& state,
                                        const std::array<bool, model::kNumLegs>& planned_stance) {
  const double dt = std::chrono::duration<double>(state.stamp - last_stamp_).count();
  last_stamp_ = state.stamp;
  estimate_.stamp = state.stamp;
  if (!ReadMeasurement(state)) {
    estimate_.valid = false;
    return estimate_;
  }
  w_B_ = gyro_bias_.Update(dt, R_WB_, w_B_raw_);

  // 1. Kinematics and dynamics at the measured joints, base velocity of the previous cycle.
  model::Configuration config{filter_.state().X_WB, estimate_.q};
  config.X_WB.linear() = R_WB_;
  model::Vector18 v = filter_.state().v;
  v.head<3>() = R_WB_.transpose() * filter_.state().v_WB;
  v.segment<3>(3) = w_B_;
  v.tail<12>() = estimate_.qd;
  model::CalcForwardKinematics(model_, config, &data_);
  model::CalcFootJacobians(model_, config, &data_);
  const model::Vector18 h = model::CalcNonlinearEffects(model_, config, v, g_W_, &data_);

  // 2.-3. Contact forces at the contact points (the paper's equation, leg Jacobian in B) and
  // contact detection along the surface normal.
  CalcContactJacobians(model_, data_, surface_.normal_W(), &J_WC_);
  CalcContactForces(J_WC_, R_WB_, estimate_.tau, h, surface_.normal_W(), &forces_);
  std::array<double, model::kNumLegs> normal{};
  for (std::size_t k = 0; k < normal.size(); ++k) {
    estimate_.f_WF[k] = forces_[k].f_W;
    normal[k] = forces_[k].normal_force;
  }
  estimate_.normal_force_n = normal;
  estimate_.contact_event = detector_.Update(normal);

  // 4. Base state: the filter trusts a foot that is both planned and detected in stance.
  std::array<bool, model::kNumLegs> stance{};
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    estimate_.in_contact[k] = detector_.in_contact(leg);
    estimate_.contact_report[k] = detector_.Classify(leg, planned_stance[k]);
    stance[k] = estimate_.in_contact[k] && planned_stance[k];
  }
  filter_.Update(dt, R_WB_, w_B_, f_B_, estimate_.q, estimate_.qd, stance);
  estimate_.base = filter_.state();

  // 5. Momentum observer at the updated velocity (M does not depend on the base pose). Its joint
  // rows are contact forces for every leg that is planned or detected in stance: a planned stance
  // leg can carry less than the detection threshold and still be on the ground.
  model::CalcMassMatrix(model_, config, &data_);
  std::array<bool, model::kNumLegs> loaded{};
  for (std::size_t k = 0; k < loaded.size(); ++k) loaded[k] = estimate_.in_contact[k] || planned_stance[k];
  observer_.Update(dt, data_.M, filter_.state().v, h, estimate_.tau, J_WC_, R_WB_, loaded);
  estimate_.external = observer_.estimate();

  // 6. Surface normal through the latest contacts. Feet and CoM move with the filter's base
  // translation update (the kinematics ran at the previous base position).
  const model::Vector3 shift = filter_.state().X_WB.translation() - config.X_WB.translation();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    estimate_.p_WF[k] = data_.p_WF[k] + shift;
    if (estimate_.contact_event[k] == ContactEvent::kTouchDown ||
        (estimate_.in_contact[k] && planned_stance[k])) {
      surface_.SetContact(leg, estimate_.p_WF[k]);
    }
  }
  surface_.Update();
  estimate_.surface_normal_W = surface_.normal_W();
  estimate_.surface_point_W = surface_.point_W();
  estimate_.p_WCm = model::CalcCenterOfMass(model_, &data_) + shift;
  estimate_.valid = true;
  return estimate_;
}

}  // namespace surefoot::estimation
