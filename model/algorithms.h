#pragma once
/// @file
/// Rigid-body algorithms over (RobotModel, RobotData): free functions, no allocation, results in
/// the workspace. Conventions (frames, leg order, generalized velocity) are in robot_model.h.
/// Real-time safe: none of these allocates, locks or throws; sizes are fixed at compile time.

#include "model/robot_model.h"

namespace surefoot::model {

/// Configuration of the floating-base robot: base pose in W and the 12 joint angles.
struct Configuration {
  Isometry3 X_WB = Isometry3::Identity();
  Vector12 q = Vector12::Zero();
};

/// Standard gravity in W, m/s^2.
inline const Vector3 kGravity_W{0.0, 0.0, -9.81};

/// Forward kinematics of every body and foot: writes X_WBody, X_BBody, p_WF, p_BF.
void CalcForwardKinematics(const RobotModel& model, const Configuration& config, RobotData* data);

/// Foot Jacobians; requires CalcForwardKinematics on the same configuration. Writes J_BF_leg
/// (3x3 per leg, in B) and J_WF (3x18, floating base, w.r.t. v as in robot_model.h).
void CalcFootJacobians(const RobotModel& model, const Configuration& config, RobotData* data);

/// Joint-space inertia M(q) by the composite-rigid-body algorithm; writes data->M (18x18).
void CalcMassMatrix(const RobotModel& model, const Configuration& config, RobotData* data);

/// Inverse dynamics by RNEA: tau = M(q) vdot + h(q, v), gravity `g_W` included; writes data->tau
/// and returns it. The first six entries are the base wrench (force; torque) in B.
const Vector18& CalcInverseDynamics(const RobotModel& model, const Configuration& config,
                                    const Vector18& v, const Vector18& vdot, const Vector3& g_W,
                                    RobotData* data);

/// Nonlinear effects h(q, v, g) = Coriolis, centrifugal and gravity forces (RNEA with vdot = 0).
const Vector18& CalcNonlinearEffects(const RobotModel& model, const Configuration& config,
                                     const Vector18& v, const Vector3& g_W, RobotData* data);

/// The bias torques h_i(q, qd, g) of one leg's three joints, as the paper's contact-force estimate
/// f_i = -(J_i^T)^-1 (tau_i - h_i) needs them: the leg's rows of CalcNonlinearEffects (it runs the
/// whole RNEA and overwrites data->tau; call CalcNonlinearEffects once when all four are needed).
Vector3 CalcLegBiasTorques(const RobotModel& model, const Configuration& config, const Vector18& v,
                           const Vector3& g_W, int leg, RobotData* data);

/// Total centre of mass in W; writes data->p_WCm. Requires CalcForwardKinematics.
const Vector3& CalcCenterOfMass(const RobotModel& model, RobotData* data);

/// Centroidal momentum matrix A_G (6x18): h_G = A_G v, linear momentum then angular momentum about
/// the total CoM, both in W. Self-contained (composite inertias, as in CRBA); also writes p_WCm.
const Matrix6x18& CalcCentroidalMomentumMatrix(const RobotModel& model, const Configuration& config,
                                               RobotData* data);

/// Kinetic energy, J: the sum over the bodies of 1/2 v_i^T I_i v_i (equals 1/2 v^T M v; it is
/// computed independently of CRBA, so each checks the other).
double CalcKineticEnergy(const RobotModel& model, const Configuration& config, const Vector18& v,
                         RobotData* data);

// ---- single-leg kinematics in the base frame (cheap, used by MPC, estimation and IK) ----

/// Foot centre of `leg` in B for the leg's joint angles q_leg = (hip, thigh, calf).
Vector3 CalcLegFootPosition(const RobotModel& model, int leg, const Vector3& q_leg);
/// d p_BF / d q_leg, 3x3, in B.
Matrix3 CalcLegJacobian(const RobotModel& model, int leg, const Vector3& q_leg);

enum class IkStatus : std::uint8_t {
  kOk = 0,
  kOutOfReach,     ///< farther than the fully stretched leg or closer than the folded one
  kJointLimit,     ///< reachable only outside the joint limits (the solution is clamped)
};

/// Analytic 3-DoF inverse kinematics of `leg` for a foot target p_BF in B, knee backward (calf
/// angle negative, as the Aliengo's limits require). Uses LegGeometry. A target has two such
/// solutions: the foot below the thigh axis in the hip frame (the standing branch) and the foot
/// above it (thigh beyond about pi/2: inverted and self-righting poses). This one takes the
/// standing branch when it is within the joint limits, else the other when that is: the
/// solution for a robot that stands. Writes the angles to *q_leg: the exact solution when kOk;
/// otherwise the standing branch's pose for the nearest reachable target (kOutOfReach) or clamped
/// to the joint limits (kJointLimit), so a caller may still use it with care. Angles are in
/// (-pi, pi], the thigh's in [lower, lower + 2 pi) when that meets its limits. Real-time safe.
IkStatus SolveLegInverseKinematics(const RobotModel& model, int leg, const Vector3& p_BF,
                                   Vector3* q_leg);
/// The same, choosing by closeness to `q_seed` (rad; e.g. the leg's current angles): of the two
/// solutions, the one within the joint limits nearest to q_seed (Euclidean in joint space); when
/// neither is within them, as above.
IkStatus SolveLegInverseKinematics(const RobotModel& model, int leg, const Vector3& p_BF,
                                   const Vector3& q_seed, Vector3* q_leg);

/// Height of the trunk origin above flat ground, m, with the base level and the joints at
/// `q`: -min over the legs of p_BF.z plus the foot radius (the lowest foot touches the ground).
double CalcStandingHeight(const RobotModel& model, const Vector12& q);

/// Nominal standing joint angles (hip, thigh, calf) = (0, 0.67, -1.3) for every leg (Unitree's
/// stand pose; docs/aliengo-parameters.md §7).
Vector12 NominalStanceJoints();

}  // namespace surefoot::model
