#pragma once
/// @file
/// The contact force of each foot from the measured joint torques (paper Sec. II-D step 4,
/// after Camurri 2017):
///
///     f_i = -(J_i^T(q_i))^-1 (tau_i - h_i(q, v, g)),
///
/// J_i the 3x3 block of foot i's Jacobian over its own leg's joints, h_i the leg's rows of the
/// nonlinear effects (Coriolis, centrifugal, gravity) of the whole floating-base robot, tau_i
/// the leg's measured joint torques. It neglects the leg's inertial term M_i qdd, so it holds in
/// the quasi-static condition the paper probes in (slow legs, no impact); during a swing or an
/// impact it is off by the leg's inertial forces (the momentum observer, momentum_observer.h,
/// covers those). Joint friction that the torque sensor does not see is an error of the
/// estimate too (about |tau_friction| / lever, ~1 N per 0.3 N m on the Aliengo).

#include <array>

#include "estimation/leg_vectors.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// Jacobians of the feet's contact points (3x18, w.r.t. v, in W), the points a foot radius below
/// each foot centre along the surface normal `n_W`: J_c = J_F - [d]x J_w with d = -radius n_W and
/// J_w the calf's angular-velocity Jacobian. A ground force acts at the contact point, not at the
/// centre of the foot sphere; with the centre's Jacobian a friction force f_t would read as a
/// moment radius * f_t (about 1 N m at 40 N) and bias the estimate. Needs CalcForwardKinematics
/// and CalcFootJacobians on `data`. Real-time safe.
void CalcContactJacobians(const model::RobotModel& model, const model::RobotData& data,
                          const model::Vector3& n_W,
                          std::array<model::Matrix3x18, model::kNumLegs>* J_WC);

/// Foot contact forces estimated from joint torques: a value (copyable, no heap).
class ContactForceEstimator {
 public:
  /// A leg whose Jacobian block has |det| below this (m^3) is singular (stretched or folded
  /// leg): its estimate is reported invalid and zero.
  static constexpr double kMinJacobianDeterminant = 1e-6;

  /// Computes the four estimates. `J_WF`: the floating-base Jacobians in W of the points where
  /// the forces act (CalcContactJacobians, or RobotData::J_WF for the foot centres); `h`: CalcNonlinearEffects at the same configuration and velocity;
  /// `tau`: measured joint torques, N m, Surefoot joint order. The forces are those the ground
  /// exerts on each foot, in W, N. Real-time safe.
  void Update(const std::array<model::Matrix3x18, model::kNumLegs>& J_WF, const model::Vector18& h,
              const model::Vector12& tau);

  /// Estimated ground reaction force on foot `leg`, in W, N (zero when not valid).
  const model::Vector3& f_WF(int leg) const { return f_WF_[static_cast<std::size_t>(leg)]; }
  const std::array<model::Vector3, model::kNumLegs>& f_WF() const { return f_WF_; }
  /// Whether the leg's Jacobian was invertible in the last Update.
  bool valid(int leg) const { return valid_[static_cast<std::size_t>(leg)]; }

 private:
  LegVectors f_WF_ = ZeroLegVectors();
  std::array<bool, model::kNumLegs> valid_{};
};

}  // namespace surefoot::estimation
