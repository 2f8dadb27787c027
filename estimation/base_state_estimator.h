#pragma once
/// @file
/// Base state estimator for the real robot: a linear Kalman filter that fuses the IMU with leg
/// kinematics and the stance feet's no-slip constraint (the filter of Bloesch 2013 in the linear
/// form of MIT's Cheetah 3, Bledt 2018). The orientation and the angular rate come from the IMU;
/// the filter estimates
///
///     x = (p_WB, v_WB, p_WF[0..3])   (18, all in W),
///
/// predicting with the IMU's specific force rotated into W plus gravity, and correcting with,
/// per leg, the kinematic foot position p_WF - p_WB = R_WB p_BF(q) and, for a stance foot, zero
/// foot velocity, v_WB = -R_WB (w_B x p_BF + J_BF qd). A swing foot's state follows its
/// kinematics (large process noise), so that it is right when the foot lands. Absolute position
/// and yaw are unobservable (they drift with the stance feet); height above the stance feet is
/// observed. The simulator's ground truth is never an input.

#include <array>
#include <chrono>

#include <Eigen/Core>

#include "config/controller_config.h"
#include "estimation/leg_vectors.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// The filter's noise figures (standard deviations) are config::BaseStateFilterConfig, section
/// estimation.base_state of config/controller.yaml.
/// Throws std::invalid_argument naming the field and value of an out-of-range figure (each must
/// be finite and > 0; the loader refuses such files first, with file and line).
void Validate(const config::BaseStateFilterConfig& settings);

/// What the estimator outputs: a value.
struct BaseState {
  model::Isometry3 X_WB = model::Isometry3::Identity();  ///< base pose in W
  model::Vector3 v_WB = model::Vector3::Zero();  ///< velocity of the base origin, in W, m/s
  model::Vector3 w_WB = model::Vector3::Zero();  ///< angular velocity of B, in W, rad/s
  model::Vector3 w_B = model::Vector3::Zero();   ///< the same in B (the IMU's rate)
  LegVectors p_WF = ZeroLegVectors();  ///< estimated foot positions in W
  /// Generalised velocity (v_B, w_B, qd) as model/ wants it.
  model::Vector18 v = model::Vector18::Zero();
};

/// IMU + leg kinematics Kalman filter: a value (copyable, no heap).
class BaseStateEstimator {
 public:
  static constexpr int kStates = 18;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;

  /// Validates `settings` (throws std::invalid_argument). `model` must outlive the estimator.
  BaseStateEstimator(const model::RobotModel& model,
                     const config::BaseStateFilterConfig& settings = {});

  /// Starts at base position p_WB with zero velocity, orientation R_WB, joints q (feet from
  /// kinematics). Real-time safe.
  void Reset(const model::Vector3& p_WB, const model::Matrix3& R_WB, const model::Vector12& q);

  /// One sample: `dt_s` since the last (clamped to (0, max_dt_s]); the IMU's orientation R_WB,
  /// angular rate w_B (rad/s, in B) and specific force f_B (m/s^2, in B); joint angles and rates;
  /// which feet are in stance. Real-time safe.
  void Update(double dt_s, const model::Matrix3& R_WB, const model::Vector3& w_B,
              const model::Vector3& f_B, const model::Vector12& q, const model::Vector12& qd,
              const std::array<bool, model::kNumLegs>& stance);

  const BaseState& state() const { return state_; }
  const StateMatrix& covariance() const { return P_; }
  const config::BaseStateFilterConfig& settings() const { return settings_; }

 private:
  void Publish(const model::Matrix3& R_WB, const model::Vector3& w_B, const model::Vector12& qd);

  const model::RobotModel* model_;
  config::BaseStateFilterConfig settings_;
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
  BaseState state_;
};

}  // namespace surefoot::estimation
