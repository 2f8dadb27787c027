#pragma once
/// @file
/// The generalised-momentum observer (De Luca 2003; used on quadrupeds as in Focchi 2020). With
/// p = M(q) v and the equations of motion M vdot + h = S^T tau + tau_ext,
///
///     pdot = S^T tau + tau_ext - h + Mdot v,
///     r(t) = K (p(t) - p(0) - integral_0^t (S^T tau - h + Mdot v + r) ds),
///
/// so that rdot = K (tau_ext - r): r follows the external generalised force tau_ext through a
/// first-order lag of time constant 1/K, with no acceleration measurement. (Mdot v - h equals the
/// C^T v - g of the textbook form; it is integrated here as the change of M over a cycle times
/// v, which needs no Christoffel symbols.)
///
/// tau_ext holds the stance feet's contact forces and any other external force. The split
/// follows Focchi 2020: each stance leg's joint rows are taken as its contact force,
/// f_i = (J_q,i^T)^-1 r_q,i; what the base rows hold beyond those forces is the external wrench
/// on the base, w_ext = r_b - sum_stance J_b,i^T f_i; a swing leg's joint rows are that leg's
/// disturbance (a collision, an early touch-down). Joint friction the torque sensors do not see
/// shows up in the joint rows as well.

#include <array>

#include "estimation/leg_vectors.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// The observer's estimate after an Update: a value.
struct ExternalForceEstimate {
  /// External wrench on the base not explained by the stance feet, in B: force (N) and torque
  /// about the base origin (N m), dual to v = (v_B, w_B).
  model::Vector6 wrench_B = model::Vector6::Zero();
  /// The same in W: force in W, torque about the base origin in W.
  model::Vector6 wrench_W = model::Vector6::Zero();
  /// Contact force of each stance leg (dynamic estimate, inertia included), in W, N; zero for a
  /// swing leg or a singular leg.
  LegVectors f_WF = ZeroLegVectors();
  /// Disturbance torque of each swing leg's joints, N m (zero for stance legs).
  LegVectors tau_leg = ZeroLegVectors();
};

/// Generalised-momentum observer: a value (copyable, no heap).
class MomentumObserver {
 public:
  /// `gain_per_s`: K, 1/s, in (0, 1000] (config estimation.momentum_observer_gain). Throws
  /// std::invalid_argument naming the value otherwise.
  explicit MomentumObserver(double gain_per_s);

  /// Starts from the momentum M v with r = 0. M: CalcMassMatrix, v: generalised velocity
  /// (robot_model.h convention).
  void Reset(const model::Matrix18& M, const model::Vector18& v);

  /// One sample after `dt_s` (> 0; K dt_s < 2 for stability, 0.2 at 250 Hz and K = 50). M, v, h
  /// (CalcNonlinearEffects at q, v) and the measured joint torques `tau` (N m) of this sample;
  /// `J_WF` the floating-base foot Jacobians (CalcFootJacobians), `R_WB` the base orientation,
  /// `stance` which feet carry load. A first Update without Reset resets. Real-time safe.
  void Update(double dt_s, const model::Matrix18& M, const model::Vector18& v,
              const model::Vector18& h, const model::Vector12& tau,
              const std::array<model::Matrix3x18, model::kNumLegs>& J_WF,
              const model::Matrix3& R_WB, const std::array<bool, model::kNumLegs>& stance);

  /// r, the estimate of tau_ext (18, dual to v).
  const model::Vector18& residual() const { return r_; }
  const ExternalForceEstimate& estimate() const { return estimate_; }
  double gain() const { return gain_; }

 private:
  double gain_;
  bool started_ = false;
  model::Matrix18 M_previous_ = model::Matrix18::Zero();
  model::Vector18 p_hat_ = model::Vector18::Zero();  // p(0) + the integral
  model::Vector18 r_ = model::Vector18::Zero();
  ExternalForceEstimate estimate_;
};

}  // namespace surefoot::estimation
