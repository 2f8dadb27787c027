#include "mpc/ocp/centroidal_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "model/algorithms.h"
#include "model/spatial.h"

namespace surefoot::mpc {
namespace {

using model::spatial::Skew;

// Columns of dT/d(yaw) and dT/d(pitch); dT/d(roll) = 0 (T's columns are the rotation axes).
void CalcZyxRateDerivatives(const Vector3& e, Matrix3* dT_dz, Matrix3* dT_dy) {
  const double cz = std::cos(e(0)), sz = std::sin(e(0));
  const double cy = std::cos(e(1)), sy = std::sin(e(1));
  dT_dz->setZero();
  dT_dz->col(1) << -cz, -sz, 0.0;
  dT_dz->col(2) << -cy * sz, cy * cz, 0.0;
  dT_dy->setZero();
  dT_dy->col(2) << -sy * cz, -sy * sz, -cy;
}

}  // namespace

LegKinematics::LegKinematics(const model::RobotModel& model, int leg) {
  for (int j = 0; j < 3; ++j) {
    const model::Body& body = model.body(model::BodyIndex(leg, j));
    X_PJ_[static_cast<std::size_t>(j)] = body.X_PJ;
    axis_[static_cast<std::size_t>(j)] = body.axis_J.normalized();
  }
  p_CalfFoot_ = model.p_CalfFoot(leg);
}

double LegKinematics::CalcExtension(const Vector3& q_leg) const {
  // In the thigh joint's frame: the knee's offset, then the foot rotated by the knee angle.
  const Vector3 p = X_PJ_[2] * (Eigen::AngleAxisd(q_leg(2), axis_[2]) * p_CalfFoot_);
  return p.norm();
}

void LegKinematics::Calc(const Vector3& q_leg, Vector3* p_BF, Matrix3* J) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::array<Vector3, 3> o, a;
  for (std::size_t k = 0; k < 3; ++k) {
    X = X * X_PJ_[k];
    o[k] = X.translation();
    a[k] = X.linear() * axis_[k];
    X.rotate(Eigen::AngleAxisd(q_leg(static_cast<Eigen::Index>(k)), axis_[k]));
  }
  *p_BF = X * p_CalfFoot_;
  for (std::size_t k = 0; k < 3; ++k) {
    J->col(static_cast<Eigen::Index>(k)) = a[k].cross(*p_BF - o[k]);
  }
}

void LegKinematics::Calc(const Vector3& q_leg, const Vector3& v, Vector3* p_BF, Matrix3* J,
                         Matrix3* dJv) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::array<Vector3, 3> a;
  std::array<Vector3, 3> o;
  for (std::size_t k = 0; k < 3; ++k) {
    X = X * X_PJ_[k];
    o[k] = X.translation();
    a[k] = X.linear() * axis_[k];
    X.rotate(Eigen::AngleAxisd(q_leg(static_cast<Eigen::Index>(k)), axis_[k]));
  }
  *p_BF = X * p_CalfFoot_;
  for (std::size_t k = 0; k < 3; ++k) {
    J->col(static_cast<Eigen::Index>(k)) = a[k].cross(*p_BF - o[k]);
  }
  // d/dq_j of J_k = a_k x (p - o_k): a_j x J_k when joint j moves joint k (j <= k), a_k x J_j when
  // it moves only the foot (j > k).
  for (int j = 0; j < 3; ++j) {
    Vector3 col = Vector3::Zero();
    const Vector3 a_j = a[static_cast<std::size_t>(j)];
    for (int k = 0; k < 3; ++k) {
      if (j <= k) {
        col += v(k) * a_j.cross(J->col(k));
      } else {
        col += v(k) * a[static_cast<std::size_t>(k)].cross(J->col(j));
      }
    }
    dJv->col(j) = col;
  }
}

Matrix3 CalcRotationFromZyx(const Vector3& e) {
  return (Eigen::AngleAxisd(e(0), Vector3::UnitZ()) * Eigen::AngleAxisd(e(1), Vector3::UnitY()) *
          Eigen::AngleAxisd(e(2), Vector3::UnitX()))
      .toRotationMatrix();
}

Matrix3 CalcZyxRateToAngularVelocity(const Vector3& e) {
  const double cz = std::cos(e(0)), sz = std::sin(e(0));
  const double cy = std::cos(e(1)), sy = std::sin(e(1));
  Matrix3 T;
  T << 0.0, -sz, cy * cz, 0.0, cz, cy * sz, 1.0, 0.0, -sy;
  return T;
}

CentroidalModel::CentroidalModel(const model::RobotModel& robot, const model::Vector12& q_nominal)
    : robot_(robot), mass_(robot.total_mass()), g_W_(model::kGravity_W) {
  model::RobotData data(robot_);
  model::Configuration config;
  config.q = q_nominal;
  model::CalcForwardKinematics(robot_, config, &data);
  // Composite CoM and inertia in B at the nominal pose (X_WB = identity, so W = B here).
  double m = 0.0;
  Vector3 mc = Vector3::Zero();
  for (int b = 0; b < model::kNumBodies; ++b) {
    const model::SpatialInertia& in = robot_.body(b).inertia;
    const auto& X = data.X_BBody[static_cast<std::size_t>(b)];
    m += in.mass;
    mc += in.mass * (X * in.p_BCm);
  }
  if (!(m > 0.0)) {
    std::ostringstream msg;
    msg << "CentroidalModel: total mass of '" << robot_.source() << "' is " << m << " kg, must be > 0";
    throw std::invalid_argument(msg.str());
  }
  mass_ = m;
  p_BCm_ = mc / m;
  I_B_.setZero();
  for (int b = 0; b < model::kNumBodies; ++b) {
    const model::SpatialInertia& in = robot_.body(b).inertia;
    const auto& X = data.X_BBody[static_cast<std::size_t>(b)];
    const Vector3 d = X * in.p_BCm - p_BCm_;
    I_B_ += X.linear() * in.I_BCm * X.linear().transpose() +
            in.mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
  }
  Eigen::LLT<Matrix3> llt(I_B_);
  if (llt.info() != Eigen::Success) {
    std::ostringstream msg;
    msg << "CentroidalModel: composite inertia of '" << robot_.source()
        << "' is not positive definite:\n" << I_B_;
    throw std::invalid_argument(msg.str());
  }
  Ibar_inv_ = (I_B_ / mass_).inverse();
  for (int i = 0; i < kNumFeet; ++i) legs_[static_cast<std::size_t>(i)] = LegKinematics(robot_, i);
}

StateVector CentroidalModel::MakeState(const Vector3& p_WB, const Vector3& euler,
                                       const model::Vector12& q_j) const {
  StateVector x = StateVector::Zero();
  x.segment<3>(idx::kBasePosition) = p_WB;
  x.segment<3>(idx::kBaseEuler) = euler;
  x.segment<12>(idx::kJoints) = q_j;
  return x;
}

void CentroidalModel::CalcKinematics(const StateVector& x, const InputVector& u, bool derivatives,
                                     NodeKinematics* kin) const {
  const Vector3 v_com = x.segment<3>(idx::kLinearMomentum);
  const Vector3 h = x.segment<3>(idx::kAngularMomentum);
  const Vector3 p_WB = x.segment<3>(idx::kBasePosition);
  const Vector3 e = x.segment<3>(idx::kBaseEuler);
  NodeKinematics& k = *kin;
  k.R_WB = CalcRotationFromZyx(e);
  k.T = CalcZyxRateToAngularVelocity(e);
  k.T_inv = k.T.inverse();
  k.M = k.R_WB * Ibar_inv_ * k.R_WB.transpose();
  k.w_WB = k.M * h;
  const Vector3 c_W = k.R_WB * p_BCm_;
  k.r_com = p_WB + c_W;
  k.p_dot = v_com - k.w_WB.cross(c_W);
  k.euler_dot = k.T_inv * k.w_WB;
  std::array<Matrix3, kNumFeet> dJv;
  for (int i = 0; i < kNumFeet; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const Vector3 q_leg = x.segment<3>(idx::LegJoints(i));
    const Vector3 qd_leg = u.segment<3>(idx::LegJointVelocities(i));
    if (derivatives) {
      legs_[s].Calc(q_leg, qd_leg, &k.p_BF[s], &k.J_B[s], &dJv[s]);
    } else {
      legs_[s].Calc(q_leg, &k.p_BF[s], &k.J_B[s]);
    }
    k.RJ[s] = k.R_WB * k.J_B[s];
    k.p_WF[s] = p_WB + k.R_WB * k.p_BF[s];
    k.d_W[s] = k.p_WF[s] - k.r_com;
    const Vector3 v_rel = k.RJ[s] * qd_leg;
    k.v_WF[s] = v_com + k.w_WB.cross(k.d_W[s]) + v_rel;
    if (!derivatives) continue;
    // Foot position: d/dp = I, d/de_k = T_k x (R p_BF), d/dq_leg = R J.
    Matrix3x24& dp = k.dp_WF_dx[s];
    dp.setZero();
    dp.block<3, 3>(0, idx::kBasePosition).setIdentity();
    const Vector3 Rp = k.R_WB * k.p_BF[s];
    for (int c = 0; c < 3; ++c) dp.col(idx::kBaseEuler + c) = k.T.col(c).cross(Rp);
    dp.block<3, 3>(0, idx::LegJoints(i)) = k.RJ[s];
  }
  if (!derivatives) return;
  // dw/de_k = T_k x w - M (T_k x h): from dR/de_k = [T_k]x R.
  for (int c = 0; c < 3; ++c) {
    const Vector3 Tk = k.T.col(c);
    k.dw_de[static_cast<std::size_t>(c)] = Tk.cross(k.w_WB) - k.M * Tk.cross(h);
  }
  k.dr_com_dx.setZero();
  k.dr_com_dx.block<3, 3>(0, idx::kBasePosition).setIdentity();
  for (int c = 0; c < 3; ++c) k.dr_com_dx.col(idx::kBaseEuler + c) = k.T.col(c).cross(c_W);
  for (int i = 0; i < kNumFeet; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const Vector3 qd_leg = u.segment<3>(idx::LegJointVelocities(i));
    const Vector3 v_rel = k.RJ[s] * qd_leg;
    const Vector3& d = k.d_W[s];
    Matrix3x24& dv = k.dv_WF_dx[s];
    dv.setZero();
    dv.block<3, 3>(0, idx::kLinearMomentum).setIdentity();
    dv.block<3, 3>(0, idx::kAngularMomentum) = -Skew(d) * k.M;
    for (int c = 0; c < 3; ++c) {
      const Vector3 Tk = k.T.col(c);
      dv.col(idx::kBaseEuler + c) = k.dw_de[static_cast<std::size_t>(c)].cross(d) +
                                    k.w_WB.cross(Tk.cross(d)) + Tk.cross(v_rel);
    }
    dv.block<3, 3>(0, idx::LegJoints(i)) = Skew(k.w_WB) * k.RJ[s] + k.R_WB * dJv[s];
    Matrix3x24& dvu = k.dv_WF_du[s];
    dvu.setZero();
    dvu.block<3, 3>(0, idx::LegJointVelocities(i)) = k.RJ[s];
  }
}

StateVector CentroidalModel::CalcFlowMap(const InputVector& u,
                                         const NodeKinematics& kin) const {
  StateVector f;
  Vector3 force = Vector3::Zero();
  Vector3 torque = Vector3::Zero();
  for (int i = 0; i < kNumFeet; ++i) {
    const Vector3 f_i = u.segment<3>(idx::Force(i));
    force += f_i;
    torque += kin.d_W[static_cast<std::size_t>(i)].cross(f_i);
  }
  f.segment<3>(idx::kLinearMomentum) = force / mass_ + g_W_;
  f.segment<3>(idx::kAngularMomentum) = torque / mass_;
  f.segment<3>(idx::kBasePosition) = kin.p_dot;
  f.segment<3>(idx::kBaseEuler) = kin.euler_dot;
  f.segment<12>(idx::kJoints) = u.segment<12>(idx::kJointVelocities);
  return f;
}

void CentroidalModel::CalcFlowMapDerivatives(const StateVector& x, const InputVector& u,
                                             const NodeKinematics& kin, StateMatrix* dfdx,
                                             StateInputMatrix* dfdu) const {
  StateMatrix& A = *dfdx;
  StateInputMatrix& B = *dfdu;
  A.setZero();
  B.setZero();
  const double inv_m = 1.0 / mass_;
  // Momentum rates.
  for (int i = 0; i < kNumFeet; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const Vector3 f_i = u.segment<3>(idx::Force(i));
    B.block<3, 3>(idx::kLinearMomentum, idx::Force(i)) = inv_m * Matrix3::Identity();
    B.block<3, 3>(idx::kAngularMomentum, idx::Force(i)) = inv_m * Skew(kin.d_W[s]);
    // d(d_i x f_i) = -f_i x dd_i, dd_i/dq_leg = R J, dd_i/de_k = T_k x d_i.
    A.block<3, 3>(idx::kAngularMomentum, idx::LegJoints(i)) = -inv_m * Skew(f_i) * kin.RJ[s];
    for (int c = 0; c < 3; ++c) {
      A.col(idx::kBaseEuler + c).segment<3>(idx::kAngularMomentum) +=
          inv_m * (kin.T.col(c).cross(kin.d_W[s])).cross(f_i);
    }
  }
  // Base position rate p_dot = v_com + (R c) x w.
  const Vector3 c_W = kin.R_WB * p_BCm_;
  A.block<3, 3>(idx::kBasePosition, idx::kLinearMomentum).setIdentity();
  A.block<3, 3>(idx::kBasePosition, idx::kAngularMomentum) = Skew(c_W) * kin.M;
  // Euler rate T^-1 w.
  A.block<3, 3>(idx::kBaseEuler, idx::kAngularMomentum) = kin.T_inv * kin.M;
  Matrix3 dT_dz, dT_dy;
  CalcZyxRateDerivatives(x.segment<3>(idx::kBaseEuler), &dT_dz, &dT_dy);
  for (int c = 0; c < 3; ++c) {
    const Vector3& dw = kin.dw_de[static_cast<std::size_t>(c)];
    A.col(idx::kBaseEuler + c).segment<3>(idx::kBasePosition) =
        (kin.T.col(c).cross(c_W)).cross(kin.w_WB) + c_W.cross(dw);
    Vector3 dT_edot = Vector3::Zero();
    if (c == 0) dT_edot = dT_dz * kin.euler_dot;
    if (c == 1) dT_edot = dT_dy * kin.euler_dot;
    A.col(idx::kBaseEuler + c).segment<3>(idx::kBaseEuler) = kin.T_inv * (dw - dT_edot);
  }
  B.block<12, 12>(idx::kJoints, idx::kJointVelocities).setIdentity();
}

}  // namespace surefoot::mpc
