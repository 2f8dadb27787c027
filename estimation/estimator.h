#pragma once
/// @file
/// The estimation step of the rt loop: from one hal::RobotState to everything the WBC, the MPC
/// and the probing state machine read. In order, each cycle:
///   1. orientation and rate from the IMU (the rate less the gyro bias learned from the
///      attitude: gyro_bias.h); forward kinematics, foot Jacobians and the nonlinear
///      effects h at the measured joints (base velocity of the previous cycle);
///   2. the contact force of each foot from the joint torques (contact_estimator.h, the paper's
///      equation, with the Jacobian of the contact point: contact_jacobians.h);
///   3. contact detection (contact_estimator.h) along the surface normal, classified against the
///      plan;
///   4. the base state Kalman filter with the detected stance feet (base_state_estimator.h);
///   5. the mass matrix and the momentum observer (momentum_observer.h);
///   6. the surface normal through the latest contacts (surface_normal.h).
/// One Estimator per thread; it shares one RobotData among the parts, so the model algorithms
/// run once a cycle.

#include <array>
#include <chrono>

#include "config/controller_config.h"
#include "estimation/base_state_estimator.h"
#include "estimation/contact_estimator.h"
#include "estimation/gyro_bias.h"
#include "estimation/momentum_observer.h"
#include "estimation/surface_normal.h"
#include "hal/hardware.h"
#include "estimation/leg_vectors.h"
#include "model/algorithms.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// Everything one estimation step produces: a value.
struct EstimatedState {
  std::chrono::nanoseconds stamp{0};
  BaseState base;                      ///< pose, twist, foot positions from the filter
  model::Vector12 q = model::Vector12::Zero();    ///< joint angles, rad
  model::Vector12 qd = model::Vector12::Zero();   ///< joint rates, rad/s
  model::Vector12 tau = model::Vector12::Zero();  ///< measured joint torques, N m
  /// Foot positions from the kinematics at the estimated base pose, in W.
  LegVectors p_WF = ZeroLegVectors();
  /// Quasi-static contact forces (paper's equation), in W, N; NaN for a leg whose estimate is not
  /// valid (singular leg).
  LegVectors f_WF = ZeroLegVectors();
  std::array<double, model::kNumLegs> normal_force_n{};  ///< along the surface normal, N
  std::array<bool, model::kNumLegs> in_contact{};          ///< debounced contact per leg
  std::array<ContactEvent, model::kNumLegs> contact_event{};    ///< touch-down / lift-off
  std::array<ContactReport, model::kNumLegs> contact_report{};  ///< against the plan
  ExternalForceEstimate external;      ///< momentum observer
  model::Vector3 surface_normal_W = model::Vector3::UnitZ();
  /// A point of that plane (the centroid of the latest foot contacts, foot centres), in W.
  model::Vector3 surface_point_W = model::Vector3::Zero();
  model::Vector3 p_WCm = model::Vector3::Zero();  ///< total centre of mass in W
  bool valid = false;  ///< false until the first Update after Reset, or when a sensor was NaN
};

/// The estimation step: an identity (non-copyable; it holds a reference to the model).
class Estimator {
 public:
  /// Throws std::invalid_argument for an out-of-range figure of `config` (the base state
  /// filter's included), naming it. `model` must outlive the Estimator.
  Estimator(const model::RobotModel& model, const config::EstimationConfig& config,
            const model::Vector3& g_W = model::kGravity_W);
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Starts from `state` with the robot standing on flat ground at z = 0: base height from the
  /// lowest foot (plus the foot radius), x = y = 0; when `standing`, the surface normal is fitted
  /// through the four feet. The detector starts with every foot out of contact (it declares
  /// contact after its N samples). The estimate is complete (feet, CoM, forces) on return.
  /// Real-time safe.
  void Reset(const hal::RobotState& state, bool standing);

  /// One cycle. `planned_stance`: which legs the controller means to stand on (for the early and
  /// missing contact reports; the filter uses feet planned and detected in stance, the observer
  /// feet planned or detected). Real-time safe; a NaN in the measurement keeps the previous estimate and
  /// marks it invalid.
  const EstimatedState& Update(const hal::RobotState& state,
                               const std::array<bool, model::kNumLegs>& planned_stance);

  const EstimatedState& estimate() const { return estimate_; }
  const model::RobotData& data() const { return data_; }
  const model::RobotModel& model() const { return model_; }
  /// The gyro bias learned so far, rad/s in B.
  const model::Vector3& gyro_bias() const { return gyro_bias_.bias(); }

 private:
  bool ReadMeasurement(const hal::RobotState& state);

  const model::RobotModel& model_;
  model::Vector3 g_W_;
  model::RobotData data_;
  std::array<model::Matrix3x18, model::kNumLegs> J_WC_{};  // contact-point Jacobians
  LegContactForces forces_{};
  ContactDetector detector_;
  BaseStateEstimator filter_;
  MomentumObserver observer_;
  SurfaceNormalEstimator surface_;
  GyroBiasEstimator gyro_bias_;
  EstimatedState estimate_;
  model::Matrix3 R_WB_ = model::Matrix3::Identity();
  model::Vector3 w_B_ = model::Vector3::Zero();      // rate less the learned bias
  model::Vector3 w_B_raw_ = model::Vector3::Zero();  // as the IMU reports it
  model::Vector3 f_B_ = model::Vector3::Zero();
  std::chrono::nanoseconds last_stamp_{0};
};

}  // namespace surefoot::estimation
