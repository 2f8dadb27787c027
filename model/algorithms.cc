#include "model/algorithms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "model/spatial.h"

// Notation (Featherstone, "Rigid Body Dynamics Algorithms", 2008): body i has parent lambda(i),
// joint motion subspace S_i, spatial velocity v_i, acceleration a_i, inertia I_i, transmitted force
// f_i, composite inertia Ic_i, all in body-i coordinates. Bodies are numbered so that a parent comes
// before its children (base 0, then hip, thigh, calf per leg): forward passes run 1..12 and
// backward passes 12..1. Body i >= 1 is moved by joint i - 1, whose rate is v[6 + i - 1].

namespace surefoot::model {

namespace {

using spatial::CrossForce;
using spatial::CrossMotion;
using spatial::ForceToParent;
using spatial::MotionToChild;

constexpr int DofOfBody(int i) { return 6 + i - 1; }

// Pose of every body in its parent (scratch_X_PBody) and its motion subspace (scratch_S) at q.
void CalcJointTransforms(const RobotModel& model, const Vector12& q, RobotData* data) {
  for (int i = 1; i < kNumBodies; ++i) {
    const Body& body = model.body(i);
    data->scratch_X_PBody[i] = spatial::JointPose(body, q[i - 1]);
    data->scratch_S[i] << Vector3::Zero(), body.axis_J;
  }
}

// Ic_i = I_i + sum over the children c of ^c X_i^T Ic_c ^c X_i (backward pass of CRBA).
void CalcCompositeInertias(const RobotModel& model, RobotData* data) {
  for (int i = 0; i < kNumBodies; ++i) data->scratch_Ic[i] = model.body(i).I_spatial;
  for (int i = kNumBodies - 1; i >= 1; --i) {
    const Matrix6 X = spatial::MotionTransformToChild(data->scratch_X_PBody[i]);
    data->scratch_Ic[model.body(i).parent] += X.transpose() * data->scratch_Ic[i] * X;
  }
}

// Column of the base rows of M for joint i: the force Ic_i S_i carried down to the base.
Vector6 CompositeForceInBase(const RobotModel& model, const RobotData& data, int i) {
  Vector6 F = data.scratch_Ic[i] * data.scratch_S[i];
  for (int j = i; j != 0; j = model.body(j).parent) F = ForceToParent(data.scratch_X_PBody[j], F);
  return F;
}

void CheckLeg(int leg) {
  if (leg < 0 || leg >= kNumLegs) std::abort();
}

double WrapToPi(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace

void CalcForwardKinematics(const RobotModel& model, const Configuration& config, RobotData* data) {
  CalcJointTransforms(model, config.q, data);
  data->X_BBody[0] = Isometry3::Identity();
  data->X_WBody[0] = config.X_WB;
  for (int i = 1; i < kNumBodies; ++i) {
    data->X_BBody[i] = data->X_BBody[model.body(i).parent] * data->scratch_X_PBody[i];
    data->X_WBody[i] = config.X_WB * data->X_BBody[i];
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    data->p_BF[leg] = data->X_BBody[BodyIndex(leg, 2)] * model.p_CalfFoot(leg);
    data->p_WF[leg] = config.X_WB * data->p_BF[leg];
  }
}

void CalcFootJacobians(const RobotModel& model, const Configuration& config, RobotData* data) {
  const Matrix3& R_WB = config.X_WB.linear();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vector3& p_BF = data->p_BF[leg];
    Matrix3& J_leg = data->J_BF_leg[leg];
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const Isometry3& X_BJ = data->X_BBody[BodyIndex(leg, j)];
      const Vector3 axis_B = X_BJ.linear() * model.body(BodyIndex(leg, j)).axis_J;
      J_leg.col(j) = axis_B.cross(p_BF - X_BJ.translation());
    }
    // p_WF = p_WB + R_WB p_BF:  d/dt = R_WB v_B + R_WB (w_B x p_BF) + R_WB J_leg qd_leg.
    Matrix3x18& J = data->J_WF[leg];
    J.setZero();
    J.leftCols<3>() = R_WB;
    J.middleCols<3>(3) = -R_WB * spatial::Skew(p_BF);
    J.middleCols<3>(6 + kJointsPerLeg * leg) = R_WB * J_leg;
  }
}

void CalcMassMatrix(const RobotModel& model, const Configuration& config, RobotData* data) {
  CalcJointTransforms(model, config.q, data);
  CalcCompositeInertias(model, data);
  Matrix18& M = data->M;
  M.setZero();
  // Ic_0 is symmetric up to round-off; make M exactly symmetric for its users.
  M.topLeftCorner<6, 6>() = 0.5 * (data->scratch_Ic[0] + data->scratch_Ic[0].transpose());
  for (int i = kNumBodies - 1; i >= 1; --i) {
    const int dof_i = DofOfBody(i);
    Vector6 F = data->scratch_Ic[i] * data->scratch_S[i];
    M(dof_i, dof_i) = data->scratch_S[i].dot(F);
    int j = i;
    while (model.body(j).parent != 0) {
      F = ForceToParent(data->scratch_X_PBody[j], F);
      j = model.body(j).parent;
      M(dof_i, DofOfBody(j)) = M(DofOfBody(j), dof_i) = data->scratch_S[j].dot(F);
    }
    F = ForceToParent(data->scratch_X_PBody[j], F);  // into the base
    M.block<6, 1>(0, dof_i) = F;
    M.block<1, 6>(dof_i, 0) = F.transpose();
  }
}

const Vector18& CalcInverseDynamics(const RobotModel& model, const Configuration& config,
                                    const Vector18& v, const Vector18& vdot, const Vector3& g_W,
                                    RobotData* data) {
  CalcJointTransforms(model, config.q, data);
  // Gravity enters as an upward acceleration of the base (Featherstone's a_0 = -a_g).
  data->scratch_v[0] = v.head<6>();
  data->scratch_a[0] = vdot.head<6>();
  data->scratch_a[0].head<3>() -= config.X_WB.linear().transpose() * g_W;
  const auto body_force = [&](int i) {
    const Matrix6& I = model.body(i).I_spatial;
    const Vector6& v_i = data->scratch_v[i];
    return Vector6(I * data->scratch_a[i] + CrossForce(v_i, I * v_i));
  };
  data->scratch_f[0] = body_force(0);
  for (int i = 1; i < kNumBodies; ++i) {
    const int parent = model.body(i).parent;
    const Isometry3& X_PBody = data->scratch_X_PBody[i];
    const Vector6& S = data->scratch_S[i];
    const Vector6 v_joint = S * v[DofOfBody(i)];
    data->scratch_v[i] = MotionToChild(X_PBody, data->scratch_v[parent]) + v_joint;
    data->scratch_a[i] = MotionToChild(X_PBody, data->scratch_a[parent]) + S * vdot[DofOfBody(i)] +
                         CrossMotion(data->scratch_v[i], v_joint);
    data->scratch_f[i] = body_force(i);
  }
  for (int i = kNumBodies - 1; i >= 1; --i) {
    data->tau[DofOfBody(i)] = data->scratch_S[i].dot(data->scratch_f[i]);
    data->scratch_f[model.body(i).parent] += ForceToParent(data->scratch_X_PBody[i], data->scratch_f[i]);
  }
  data->tau.head<6>() = data->scratch_f[0];
  return data->tau;
}

const Vector18& CalcNonlinearEffects(const RobotModel& model, const Configuration& config,
                                     const Vector18& v, const Vector3& g_W, RobotData* data) {
  return CalcInverseDynamics(model, config, v, Vector18::Zero(), g_W, data);
}

Vector3 CalcLegBiasTorques(const RobotModel& model, const Configuration& config, const Vector18& v,
                           const Vector3& g_W, int leg, RobotData* data) {
  CheckLeg(leg);
  return CalcNonlinearEffects(model, config, v, g_W, data).segment<3>(6 + kJointsPerLeg * leg);
}

const Vector3& CalcCenterOfMass(const RobotModel& model, RobotData* data) {
  Vector3 sum = Vector3::Zero();
  double mass = 0.0;
  for (int i = 0; i < kNumBodies; ++i) {
    const SpatialInertia& inertia = model.body(i).inertia;
    sum += inertia.mass * (data->X_WBody[i] * inertia.p_BCm);
    mass += inertia.mass;
  }
  data->p_WCm = sum / mass;
  return data->p_WCm;
}

const Matrix6x18& CalcCentroidalMomentumMatrix(const RobotModel& model, const Configuration& config,
                                               RobotData* data) {
  CalcJointTransforms(model, config.q, data);
  CalcCompositeInertias(model, data);
  // The base rows of M map v to the whole robot's momentum in B about the base origin.
  Matrix6x18& A = data->A_G;
  const Matrix6& Ic_base = data->scratch_Ic[0];
  A.leftCols<6>() = Ic_base;
  for (int i = 1; i < kNumBodies; ++i) A.col(DofOfBody(i)) = CompositeForceInBase(model, *data, i);

  // Ic_base's lower-left block is m [p_BCm]x.
  const double mass = Ic_base(0, 0);
  const Matrix3 mC = Ic_base.bottomLeftCorner<3, 3>();
  const Vector3 p_BCm = Vector3(mC(2, 1), mC(0, 2), mC(1, 0)) / mass;
  data->p_WCm = config.X_WB * p_BCm;

  // Momentum about the CoM: k_G = k_B - p_BCm x l, then both rotated into W.
  const Matrix3& R_WB = config.X_WB.linear();
  for (int c = 0; c < kNumDofs; ++c) {
    const Vector3 l_B = A.block<3, 1>(0, c);
    const Vector3 k_B = A.block<3, 1>(3, c);
    A.block<3, 1>(0, c) = R_WB * l_B;
    A.block<3, 1>(3, c) = R_WB * (k_B - p_BCm.cross(l_B));
  }
  return A;
}

double CalcKineticEnergy(const RobotModel& model, const Configuration& config, const Vector18& v,
                         RobotData* data) {
  CalcJointTransforms(model, config.q, data);
  data->scratch_v[0] = v.head<6>();
  double energy = 0.0;
  for (int i = 0; i < kNumBodies; ++i) {
    if (i > 0) {
      data->scratch_v[i] = MotionToChild(data->scratch_X_PBody[i], data->scratch_v[model.body(i).parent]) +
                           data->scratch_S[i] * v[DofOfBody(i)];
    }
    const Vector6& v_i = data->scratch_v[i];
    energy += 0.5 * v_i.dot(model.body(i).I_spatial * v_i);
  }
  return energy;
}

Vector3 CalcLegFootPosition(const RobotModel& model, int leg, const Vector3& q_leg) {
  CheckLeg(leg);
  Isometry3 X_BBody = Isometry3::Identity();
  for (int j = 0; j < kJointsPerLeg; ++j) {
    X_BBody = X_BBody * spatial::JointPose(model.body(BodyIndex(leg, j)), q_leg[j]);
  }
  return X_BBody * model.p_CalfFoot(leg);
}

Matrix3 CalcLegJacobian(const RobotModel& model, int leg, const Vector3& q_leg) {
  CheckLeg(leg);
  std::array<Isometry3, kJointsPerLeg> X_BJ;
  Isometry3 X_BBody = Isometry3::Identity();
  for (int j = 0; j < kJointsPerLeg; ++j) {
    X_BBody = X_BBody * spatial::JointPose(model.body(BodyIndex(leg, j)), q_leg[j]);
    X_BJ[j] = X_BBody;
  }
  const Vector3 p_BF = X_BBody * model.p_CalfFoot(leg);
  Matrix3 J;
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const Vector3 axis_B = X_BJ[j].linear() * model.body(BodyIndex(leg, j)).axis_J;
    J.col(j) = axis_B.cross(p_BF - X_BJ[j].translation());
  }
  return J;
}

namespace {

bool WithinLimits(const RobotModel& model, int leg, const Vector3& q_leg) {
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const JointLimits& limits = model.joint_limits(JointIndex(leg, j));
    if (q_leg[j] < limits.lower || q_leg[j] > limits.upper) return false;
  }
  return true;
}

// The two knee-backward solutions of the leg IK: [0] the foot below the thigh axis in the hip
// frame, [1] above it (equal where the foot is level with the axis). `reachable` false: the
// target was moved to the nearest reachable one.
struct LegIkSolutions {
  std::array<Vector3, 2> q;
  bool reachable = true;
};

LegIkSolutions CalcLegIkSolutions(const RobotModel& model, int leg, const Vector3& p_BF) {
  const LegGeometry& geometry = model.leg_geometry(leg);
  const double d = geometry.hip_to_thigh_y;
  const double l1 = geometry.thigh_length;
  const double l2 = geometry.calf_length;
  LegIkSolutions out;

  // Hip (about x): in the (y, z) plane the thigh joint sits at the lateral offset d and the foot
  // at s_z from it along the leg plane's z, so |p_yz|^2 = d^2 + s_z^2. Rx(q_hip) (d, s_z) =
  // (p_y, p_z), s_z = -+sqrt(|p_yz|^2 - d^2): foot below or above the thigh axis.
  const Vector3 p_HipFoot = p_BF - geometry.p_BHip;
  double r2_yz = p_HipFoot.y() * p_HipFoot.y() + p_HipFoot.z() * p_HipFoot.z();
  if (r2_yz < d * d) {
    out.reachable = false;
    r2_yz = d * d;
  }
  const double s_x = p_HipFoot.x();
  // Thigh and calf (about y) in the leg plane: the foot at (s_x, s_z) from the thigh joint,
  // s_x = -l1 sin q1 - l2 sin(q1 + q2), s_z = -l1 cos q1 - l2 cos(q1 + q2). The calf angle
  // depends on s_z^2 only, so both branches share it.
  const double s_z_below = -std::sqrt(r2_yz - d * d);
  double cos_calf = (s_x * s_x + s_z_below * s_z_below - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cos_calf > 1.0 || cos_calf < -1.0) {
    out.reachable = false;
    cos_calf = std::clamp(cos_calf, -1.0, 1.0);
  }
  const double q_calf = -std::acos(cos_calf);  // knee backward
  const JointLimits& thigh_limits = model.joint_limits(JointIndex(leg, 1));
  for (std::size_t branch = 0; branch < 2; ++branch) {
    const double s_z = branch == 0 ? s_z_below : -s_z_below;
    const double q_hip = WrapToPi(std::atan2(p_HipFoot.z(), p_HipFoot.y()) - std::atan2(s_z, d));
    // (l1 + l2 cos q2, l2 sin q2) rotated by q1 is (-s_z, -s_x).
    double q_thigh = WrapToPi(std::atan2(-s_x, -s_z) -
                              std::atan2(l2 * std::sin(q_calf), l1 + l2 * std::cos(q_calf)));
    if (q_thigh < thigh_limits.lower && q_thigh + 2.0 * std::numbers::pi <= thigh_limits.upper) {
      q_thigh += 2.0 * std::numbers::pi;
    }
    out.q[branch] = Vector3(q_hip, q_thigh, q_calf);
  }
  return out;
}

// The standing branch clamped to the joint limits (no branch is within them), or as it is.
IkStatus ClampStandingBranch(const RobotModel& model, int leg, const LegIkSolutions& solutions,
                             Vector3* q_leg) {
  IkStatus status = solutions.reachable ? IkStatus::kOk : IkStatus::kOutOfReach;
  *q_leg = solutions.q[0];
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const JointLimits& limits = model.joint_limits(JointIndex(leg, j));
    if ((*q_leg)[j] < limits.lower || (*q_leg)[j] > limits.upper) {
      if (status == IkStatus::kOk) status = IkStatus::kJointLimit;
      (*q_leg)[j] = std::clamp((*q_leg)[j], limits.lower, limits.upper);
    }
  }
  return status;
}

}  // namespace

IkStatus SolveLegInverseKinematics(const RobotModel& model, int leg, const Vector3& p_BF,
                                   Vector3* q_leg) {
  CheckLeg(leg);
  const LegIkSolutions solutions = CalcLegIkSolutions(model, leg, p_BF);
  if (solutions.reachable) {
    for (const Vector3& q : solutions.q) {
      if (WithinLimits(model, leg, q)) {
        *q_leg = q;
        return IkStatus::kOk;
      }
    }
  }
  return ClampStandingBranch(model, leg, solutions, q_leg);
}

IkStatus SolveLegInverseKinematics(const RobotModel& model, int leg, const Vector3& p_BF,
                                   const Vector3& q_seed, Vector3* q_leg) {
  CheckLeg(leg);
  const LegIkSolutions solutions = CalcLegIkSolutions(model, leg, p_BF);
  if (solutions.reachable) {
    const bool in[2] = {WithinLimits(model, leg, solutions.q[0]),
                        WithinLimits(model, leg, solutions.q[1])};
    if (in[0] || in[1]) {
      const bool above = !in[0] || (in[1] && (solutions.q[1] - q_seed).squaredNorm() <
                                                  (solutions.q[0] - q_seed).squaredNorm());
      *q_leg = solutions.q[above ? 1 : 0];
      return IkStatus::kOk;
    }
  }
  return ClampStandingBranch(model, leg, solutions, q_leg);
}

double CalcStandingHeight(const RobotModel& model, const Vector12& q) {
  double lowest_z = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double z = CalcLegFootPosition(model, leg, q.segment<3>(kJointsPerLeg * leg)).z();
    lowest_z = leg == 0 ? z : std::min(lowest_z, z);
  }
  return -lowest_z + model.foot_radius();
}

Vector12 NominalStanceJoints() {
  Vector12 q;
  for (int leg = 0; leg < kNumLegs; ++leg) q.segment<3>(kJointsPerLeg * leg) << 0.0, 0.67, -1.3;
  return q;
}

}  // namespace surefoot::model
