#pragma once
/// @file
/// The paper's centroidal dynamics (Orin et al.), in OCS2's single-rigid-body form: the composite
/// inertia and the CoM offset are those of the nominal standing pose, constant in the base frame,
/// and joint motion does not enter the momentum (OCS2 `CentroidalModelType::SingleRigidBodyDynamics`).
/// The contact forces still act at the feet given by the full leg kinematics of q_j. This is far
/// cheaper than the full centroidal model (no centroidal momentum matrix per node) and the
/// Aliengo's legs carry only 13 kg of its 25 kg close to the hips.
///
///   d(v_com)/dt   = sum_i f_i / m + g
///   d(h_ang/m)/dt = sum_i (p_WF_i - r_com) x f_i / m
///   w_WB          = R Ibar^-1 R^T (h_ang / m),      Ibar = I_B / m (nominal, in B)
///   d(p_WB)/dt    = v_com - w_WB x (R p_BCm)
///   d(euler)/dt   = T(euler)^-1 w_WB               (w = T(euler) d(euler)/dt, ZYX)
///   d(q_j)/dt     = qd_j
/// with r_com = p_WB + R p_BCm. The world velocity of a foot consistent with this motion is
///   v_WF_i = v_com + w_WB x (p_WF_i - r_com) + R J_i(q_i) qd_i.
/// All derivatives are analytic; tests/mpc checks them against finite differences.

#include <array>

#include "model/robot_model.h"
#include "mpc/ocp/types.h"

namespace surefoot::mpc {

/// The kinematics of one leg as a chain of three revolute joints in the base frame, built from the
/// model's joint frames; it also gives the second-order term d(J(q) v)/dq that the foot-velocity
/// linearisation needs. A value.
class LegKinematics {
 public:
  LegKinematics() = default;
  /// Takes the joint frames, axes and the foot offset of `leg` (0..3) from `model`.
  LegKinematics(const model::RobotModel& model, int leg);

  /// Foot centre p_BF (m) and Jacobian J = d p_BF / d q_leg (3x3), both in B, at q_leg (rad).
  void Calc(const Vector3& q_leg, Vector3* p_BF, Matrix3* J) const;
  /// The same and dJv = d(J(q) v)/dq (3x3) for the joint rates v (rad/s).
  void Calc(const Vector3& q_leg, const Vector3& v, Vector3* p_BF, Matrix3* J, Matrix3* dJv) const;
  /// Distance from the thigh (second) joint's origin to the foot centre at q_leg, m: the leg's
  /// extension, which depends on the knee (third) joint alone.
  double CalcExtension(const Vector3& q_leg) const;

 private:
  std::array<Eigen::Isometry3d, 3> X_PJ_{};  // joint frame in its parent at q = 0
  std::array<Vector3, 3> axis_{};            // joint axis in the joint frame
  Vector3 p_CalfFoot_ = Vector3::Zero();
};

/// Rotation R_WB = Rz(yaw) Ry(pitch) Rx(roll) for e = (yaw, pitch, roll).
Matrix3 CalcRotationFromZyx(const Vector3& e);
/// T(e) with w_W = T(e) de/dt for ZYX Euler angles (singular at pitch = +-pi/2).
Matrix3 CalcZyxRateToAngularVelocity(const Vector3& e);

/// Everything about one node (x, u) that several terms need, computed once (OCS2's
/// "pre-computation"). Fields marked (d) are filled only when derivatives are requested.
struct NodeKinematics {
  Matrix3 R_WB = Matrix3::Identity();
  Matrix3 T = Matrix3::Identity();      ///< w = T de/dt
  Matrix3 T_inv = Matrix3::Identity();
  Matrix3 M = Matrix3::Identity();      ///< R Ibar^-1 R^T: w_WB = M h_ang/m
  Vector3 w_WB = Vector3::Zero();       ///< base angular velocity in W, rad/s
  Vector3 p_dot = Vector3::Zero();      ///< base origin velocity in W
  Vector3 euler_dot = Vector3::Zero();
  Vector3 r_com = Vector3::Zero();      ///< CoM in W
  std::array<Vector3, kNumFeet> p_BF{};     ///< foot centres in B
  std::array<Vector3, kNumFeet> p_WF{};     ///< foot centres in W
  std::array<Vector3, kNumFeet> d_W{};      ///< p_WF - r_com
  std::array<Vector3, kNumFeet> v_WF{};     ///< foot velocities in W
  std::array<Matrix3, kNumFeet> J_B{};      ///< d p_BF / d q_leg, in B
  std::array<Matrix3, kNumFeet> RJ{};       ///< R_WB J_B
  // (d) derivatives with respect to x (3 x 24) and u (3 x 24).
  std::array<Vector3, 3> dw_de{};           ///< d w_WB / d e_k
  Matrix3x24 dr_com_dx = Matrix3x24::Zero();
  std::array<Matrix3x24, kNumFeet> dp_WF_dx{};
  std::array<Matrix3x24, kNumFeet> dv_WF_dx{};
  std::array<Matrix3x24, kNumFeet> dv_WF_du{};
};

/// The centroidal model of the robot: mass, nominal inertia and CoM, and the leg kinematics.
/// A value; built once from the RobotModel (which it keeps, for the IK of the references).
class CentroidalModel {
 public:
  /// Computes the composite inertia and CoM of `robot` at `q_nominal` (joint angles, rad) by
  /// forward kinematics. Throws std::invalid_argument when the inertia is not positive definite.
  CentroidalModel(const model::RobotModel& robot, const model::Vector12& q_nominal);

  const model::RobotModel& robot() const { return robot_; }
  double mass() const { return mass_; }                     ///< kg
  const Vector3& p_BCm() const { return p_BCm_; }           ///< nominal CoM in B, m
  const Matrix3& I_B() const { return I_B_; }               ///< nominal inertia about the CoM, in B
  const Vector3& gravity() const { return g_W_; }           ///< m/s^2, in W
  const LegKinematics& leg(int i) const { return legs_[static_cast<std::size_t>(i)]; }

  /// Fills *kin at (x, u); with `derivatives` also the (d) fields. Allocation-free.
  void CalcKinematics(const StateVector& x, const InputVector& u, bool derivatives,
                      NodeKinematics* kin) const;
  /// Flow map dx/dt = f(x, u); needs CalcKinematics on the same (x, u).
  StateVector CalcFlowMap(const InputVector& u, const NodeKinematics& kin) const;
  /// df/dx and df/du; needs CalcKinematics with derivatives on the same (x, u).
  void CalcFlowMapDerivatives(const StateVector& x, const InputVector& u, const NodeKinematics& kin,
                              StateMatrix* dfdx, StateInputMatrix* dfdu) const;

  /// The state that stands still at base pose (p_WB, euler) with joints q_j: zero momentum.
  StateVector MakeState(const Vector3& p_WB, const Vector3& euler, const model::Vector12& q_j) const;

 private:
  model::RobotModel robot_;
  double mass_ = 0.0;
  Vector3 p_BCm_ = Vector3::Zero();
  Matrix3 I_B_ = Matrix3::Identity();
  Matrix3 Ibar_inv_ = Matrix3::Identity();  // (I_B / m)^-1
  Vector3 g_W_{0.0, 0.0, -9.81};
  std::array<LegKinematics, kNumFeet> legs_{};
};

}  // namespace surefoot::mpc
