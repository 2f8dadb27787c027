#include "mpc/ocp/terms.h"

#include <cmath>

#include "model/support_polygon.h"

namespace surefoot::mpc {
namespace {

int CountStance(const NodeParams& p) {
  int n = 0;
  for (bool c : p.contact) n += c ? 1 : 0;
  return n;
}

// The three support feet other than `excluded`, counter-clockwise seen from above.
std::array<int, 3> SupportTriangle(const NodeKinematics& kin, int excluded) {
  std::array<int, 3> t{};
  int n = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    if (leg != excluded) t[static_cast<std::size_t>(n++)] = leg;
  }
  const Vector2 a = kin.p_WF[static_cast<std::size_t>(t[0])].head<2>();
  const Vector2 b = kin.p_WF[static_cast<std::size_t>(t[1])].head<2>();
  const Vector2 c = kin.p_WF[static_cast<std::size_t>(t[2])].head<2>();
  if (!model::IsCounterClockwise(a, b, c)) std::swap(t[1], t[2]);
  return t;
}

}  // namespace

// ---- costs ---------------------------------------------------------------------------------------

StateTrackingCost::StateTrackingCost(std::string name, const StateVector& q_diagonal)
    : CostTerm(std::move(name)), q_(q_diagonal) {}

double StateTrackingCost::CalcValue(const NodeContext& node) const {
  const StateVector e = node.x - node.params.x_ref;
  return 0.5 * e.dot(q_.cwiseProduct(e));
}

void StateTrackingCost::AddQuadraticApproximation(const NodeContext& node, double scale,
                                                  CostApproximation* approx) const {
  const StateVector e = node.x - node.params.x_ref;
  const StateVector qe = q_.cwiseProduct(e);
  approx->value += scale * 0.5 * e.dot(qe);
  approx->dfdx += scale * qe;
  approx->dfdxx.diagonal() += scale * q_;
}

InputTrackingCost::InputTrackingCost(std::string name, const InputVector& r_diagonal)
    : CostTerm(std::move(name)), r_(r_diagonal) {}

double InputTrackingCost::CalcValue(const NodeContext& node) const {
  const InputVector e = node.u - node.params.u_ref;
  return 0.5 * e.dot(r_.cwiseProduct(e));
}

void InputTrackingCost::AddQuadraticApproximation(const NodeContext& node, double scale,
                                                  CostApproximation* approx) const {
  const InputVector e = node.u - node.params.u_ref;
  const InputVector re = r_.cwiseProduct(e);
  approx->value += scale * 0.5 * e.dot(re);
  approx->dfdu += scale * re;
  approx->dfduu.diagonal() += scale * r_;
}

FootPositionTrackingCost::FootPositionTrackingCost(std::string name, double weight)
    : CostTerm(std::move(name)), w_(weight) {}

double FootPositionTrackingCost::CalcValue(const NodeContext& node) const {
  double v = 0.0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    v += 0.5 * w_ * (node.kin.p_WF[l] - node.params.p_WF_ref[l]).squaredNorm();
  }
  return v;
}

void FootPositionTrackingCost::AddGradient(const NodeContext& node, double scale,
                                           CostApproximation* approx) const {
  const double w = scale * w_;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    const Vector3 r = node.kin.p_WF[l] - node.params.p_WF_ref[l];
    approx->value += 0.5 * w * r.squaredNorm();
    approx->dfdx.noalias() += w * node.kin.dp_WF_dx[l].transpose() * r;
  }
}

void FootPositionTrackingCost::AddQuadraticApproximation(const NodeContext& node, double scale,
                                                         CostApproximation* approx) const {
  AddGradient(node, scale, approx);
  const double w = scale * w_;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const Matrix3x24& J = node.kin.dp_WF_dx[static_cast<std::size_t>(leg)];
    // J is zero outside the base pose (6..11) and the leg's joints: update those blocks only.
    const int j = idx::LegJoints(leg);
    const Eigen::Matrix<double, 3, 6> Jb = J.middleCols<6>(idx::kBasePosition);
    const Matrix3 Jq = J.middleCols<3>(j);
    approx->dfdxx.block<6, 6>(idx::kBasePosition, idx::kBasePosition).noalias() += w * Jb.transpose() * Jb;
    approx->dfdxx.block<6, 3>(idx::kBasePosition, j).noalias() += w * Jb.transpose() * Jq;
    approx->dfdxx.block<3, 6>(j, idx::kBasePosition).noalias() += w * Jq.transpose() * Jb;
    approx->dfdxx.block<3, 3>(j, j).noalias() += w * Jq.transpose() * Jq;
  }
}

FootVelocityTrackingCost::FootVelocityTrackingCost(std::string name, double weight)
    : CostTerm(std::move(name)), w_(weight) {}

double FootVelocityTrackingCost::CalcValue(const NodeContext& node) const {
  double v = 0.0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    v += 0.5 * w_ * (node.kin.v_WF[l] - node.params.v_WF_ref[l]).squaredNorm();
  }
  return v;
}

void FootVelocityTrackingCost::AddGradient(const NodeContext& node, double scale,
                                           CostApproximation* approx) const {
  const double w = scale * w_;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    const Vector3 r = node.kin.v_WF[l] - node.params.v_WF_ref[l];
    const int ju = idx::LegJointVelocities(leg);
    const Matrix3 Ju = node.kin.dv_WF_du[l].middleCols<3>(ju);
    approx->value += 0.5 * w * r.squaredNorm();
    approx->dfdx.noalias() += w * node.kin.dv_WF_dx[l].transpose() * r;
    approx->dfdu.segment<3>(ju).noalias() += w * Ju.transpose() * r;
  }
}

void FootVelocityTrackingCost::AddQuadraticApproximation(const NodeContext& node, double scale,
                                                         CostApproximation* approx) const {
  AddGradient(node, scale, approx);
  const double w = scale * w_;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    const Matrix3x24& Jx = node.kin.dv_WF_dx[l];
    const int ju = idx::LegJointVelocities(leg);
    const Matrix3 Ju = node.kin.dv_WF_du[l].middleCols<3>(ju);
    const int jq = idx::LegJoints(leg);
    // Jx is zero but in the momentum (0..5), the base orientation (9..11) and the leg's joints
    // (CentroidalModel::CalcKinematics): the Gauss-Newton blocks of those columns only.
    Eigen::Matrix<double, 3, 12> Jc;
    Jc << Jx.middleCols<6>(idx::kLinearMomentum), Jx.middleCols<3>(idx::kBaseEuler),
        Jx.middleCols<3>(jq);
    const Eigen::Matrix<double, 12, 3> wJct = w * Jc.transpose();
    const Eigen::Matrix<double, 12, 12> G = wJct.lazyProduct(Jc);
    const Eigen::Matrix<double, 3, 12> Gu = (w * Ju.transpose()).lazyProduct(Jc);
    constexpr int m = idx::kLinearMomentum;
    constexpr int e = idx::kBaseEuler;
    Eigen::Matrix<double, kStateDim, kStateDim>& H = approx->dfdxx;
    H.block<6, 6>(m, m) += G.block<6, 6>(0, 0);
    H.block<6, 3>(m, e) += G.block<6, 3>(0, 6);
    H.block<6, 3>(m, jq) += G.block<6, 3>(0, 9);
    H.block<3, 6>(e, m) += G.block<3, 6>(6, 0);
    H.block<3, 3>(e, e) += G.block<3, 3>(6, 6);
    H.block<3, 3>(e, jq) += G.block<3, 3>(6, 9);
    H.block<3, 6>(jq, m) += G.block<3, 6>(9, 0);
    H.block<3, 3>(jq, e) += G.block<3, 3>(9, 6);
    H.block<3, 3>(jq, jq) += G.block<3, 3>(9, 9);
    approx->dfdux.block<3, 6>(ju, m) += Gu.leftCols<6>();
    approx->dfdux.block<3, 3>(ju, e) += Gu.middleCols<3>(6);
    approx->dfdux.block<3, 3>(ju, jq) += Gu.rightCols<3>();
    approx->dfduu.block<3, 3>(ju, ju).noalias() += w * Ju.transpose() * Ju;
  }
}

// ---- equality constraints ----------------------------------------------------------------------

int StanceFootVelocityConstraint::CalcNumRows(const NodeParams& params) const {
  return 3 * CountStance(params);
}

void StanceFootVelocityConstraint::Calc(const NodeContext& node, bool jacobians,
                                        ConstraintValues* out) const {
  int r = 0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    if (!node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    out->value.segment<3>(r) =
        node.kin.v_WF[l] + (k_p_ * n.dot(node.kin.p_WF[l] - node.params.p_WF_ref[l])) * n;
    if (jacobians) {
      out->dhdx.middleRows<3>(r).noalias() =
          node.kin.dv_WF_dx[l] + (k_p_ * n) * (n.transpose() * node.kin.dp_WF_dx[l]);
      out->dhdu.middleRows<3>(r) = node.kin.dv_WF_du[l];
    }
    r += 3;
  }
  out->rows = r;
}

int SwingZeroForceConstraint::CalcNumRows(const NodeParams& params) const {
  return 3 * (kNumFeet - CountStance(params));
}

void SwingZeroForceConstraint::Calc(const NodeContext& node, bool jacobians,
                                    ConstraintValues* out) const {
  int r = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    if (node.params.contact[static_cast<std::size_t>(leg)]) continue;
    out->value.segment<3>(r) = node.u.segment<3>(idx::Force(leg));
    if (jacobians) {
      out->dhdx.middleRows<3>(r).setZero();
      out->dhdu.middleRows<3>(r).setZero();
      out->dhdu.block<3, 3>(r, idx::Force(leg)).setIdentity();
    }
    r += 3;
  }
  out->rows = r;
}

int SwingNormalVelocityConstraint::CalcNumRows(const NodeParams& params) const {
  return kNumFeet - CountStance(params);
}

void SwingNormalVelocityConstraint::Calc(const NodeContext& node, bool jacobians,
                                         ConstraintValues* out) const {
  int r = 0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    if (node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    out->value(r) = n.dot(node.kin.v_WF[l] - node.params.v_WF_ref[l]) +
                    k_p_ * n.dot(node.kin.p_WF[l] - node.params.p_WF_ref[l]);
    if (jacobians) {
      out->dhdx.row(r) = n.transpose() * (node.kin.dv_WF_dx[l] + k_p_ * node.kin.dp_WF_dx[l]);
      out->dhdu.row(r) = n.transpose() * node.kin.dv_WF_du[l];
    }
    ++r;
  }
  out->rows = r;
}

// ---- inequality constraints --------------------------------------------------------------------

FrictionConeConstraint::FrictionConeConstraint(std::string name, double friction_coefficient,
                                               double regularization)
    : ConstraintTerm(std::move(name)), mu_c_(friction_coefficient), eps_(regularization) {}

int FrictionConeConstraint::CalcNumRows(const NodeParams& params) const {
  return CountStance(params);
}

void FrictionConeConstraint::Calc(const NodeContext& node, bool jacobians,
                                  ConstraintValues* out) const {
  int r = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (!node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    const Vector3 f = node.u.segment<3>(idx::Force(leg));
    const double f_n = n.dot(f);
    const Vector3 f_t = f - f_n * n;
    const double root = std::sqrt(f_t.squaredNorm() + eps_);
    out->value(r) = mu_c_ * f_n - root;
    if (jacobians) {
      out->dhdx.row(r).setZero();
      out->dhdu.row(r).setZero();
      // d|f_t|/df = f_t / root since f_t = (I - n n') f and (I - n n') f_t = f_t.
      out->dhdu.block<1, 3>(r, idx::Force(leg)) = (mu_c_ * n - f_t / root).transpose();
    }
    ++r;
  }
  out->rows = r;
}

void FrictionConeConstraint::AddBarrierApproximation(const NodeContext& node,
                                                     const RelaxedBarrier& barrier, double scale,
                                                     ConstraintValues*,
                                                     CostApproximation* approx) const {
  // Each row depends on one foot's force only: 3x3 blocks instead of the default's full rows.
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (!node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    const Vector3 f = node.u.segment<3>(idx::Force(leg));
    const double f_n = n.dot(f);
    const Vector3 f_t = f - f_n * n;
    const double root = std::sqrt(f_t.squaredNorm() + eps_);
    const double h = mu_c_ * f_n - root;
    // d|f_t|/df = f_t / root since f_t = (I - n n') f and (I - n n') f_t = f_t.
    const Vector3 dh = mu_c_ * n - f_t / root;
    const double d1 = scale * barrier.Derivative(h);
    const double d2 = scale * barrier.SecondDerivative(h);
    // d2h/df2 = -(P / root - f_t f_t' / root^3), P = I - n n'.
    const Matrix3 P = Matrix3::Identity() - n * n.transpose();
    const Matrix3 d2h = -(P / root - f_t * f_t.transpose() / (root * root * root));
    const int c = idx::Force(leg);
    approx->value += scale * barrier.Value(h);
    approx->dfdu.segment<3>(c) += d1 * dh;
    approx->dfduu.block<3, 3>(c, c) += d2 * dh * dh.transpose() + d1 * d2h;
  }
}

ContactForceLimitConstraint::ContactForceLimitConstraint(std::string name, double max_normal_force)
    : ConstraintTerm(std::move(name)), f_max_(max_normal_force) {}

int ContactForceLimitConstraint::CalcNumRows(const NodeParams& params) const {
  return CountStance(params);
}

void ContactForceLimitConstraint::Calc(const NodeContext& node, bool jacobians,
                                       ConstraintValues* out) const {
  int r = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (!node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    out->value(r) = f_max_ - n.dot(node.u.segment<3>(idx::Force(leg)));
    if (jacobians) {
      out->dhdx.row(r).setZero();
      out->dhdu.row(r).setZero();
      out->dhdu.block<1, 3>(r, idx::Force(leg)) = -n.transpose();
    }
    ++r;
  }
  out->rows = r;
}

void ContactForceLimitConstraint::AddBarrierApproximation(const NodeContext& node,
                                                          const RelaxedBarrier& barrier,
                                                          double scale, ConstraintValues*,
                                                          CostApproximation* approx) const {
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (!node.params.contact[l]) continue;
    const Vector3& n = node.params.normal_W[l];
    const double h = f_max_ - n.dot(node.u.segment<3>(idx::Force(leg)));
    const int c = idx::Force(leg);
    approx->value += scale * barrier.Value(h);
    approx->dfdu.segment<3>(c) -= scale * barrier.Derivative(h) * n;
    approx->dfduu.block<3, 3>(c, c) += scale * barrier.SecondDerivative(h) * n * n.transpose();
  }
}

JointPositionLimitConstraint::JointPositionLimitConstraint(std::string name, const Vector12& lower,
                                                           const Vector12& upper)
    : ConstraintTerm(std::move(name)) {
  for (int j = 0; j < 12; ++j) {
    if (std::isfinite(lower(j))) {
      joint_[static_cast<std::size_t>(rows_)] = j;
      sign_[static_cast<std::size_t>(rows_)] = 1.0;
      bound_[static_cast<std::size_t>(rows_++)] = lower(j);
    }
    if (std::isfinite(upper(j))) {
      joint_[static_cast<std::size_t>(rows_)] = j;
      sign_[static_cast<std::size_t>(rows_)] = -1.0;
      bound_[static_cast<std::size_t>(rows_++)] = upper(j);
    }
  }
}

int JointPositionLimitConstraint::CalcNumRows(const NodeParams&) const { return rows_; }

void JointPositionLimitConstraint::Calc(const NodeContext& node, bool jacobians,
                                        ConstraintValues* out) const {
  for (int r = 0; r < rows_; ++r) {
    const auto s = static_cast<std::size_t>(r);
    const int col = idx::kJoints + joint_[s];
    out->value(r) = sign_[s] * (node.x(col) - bound_[s]);
    if (jacobians) {
      out->dhdx.row(r).setZero();
      out->dhdu.row(r).setZero();
      out->dhdx(r, col) = sign_[s];
    }
  }
  out->rows = rows_;
}

void JointPositionLimitConstraint::AddBarrierApproximation(const NodeContext& node,
                                                           const RelaxedBarrier& barrier,
                                                           double scale, ConstraintValues*,
                                                           CostApproximation* approx) const {
  for (int r = 0; r < rows_; ++r) {
    const auto s = static_cast<std::size_t>(r);
    const int col = idx::kJoints + joint_[s];
    const double h = sign_[s] * (node.x(col) - bound_[s]);
    approx->value += scale * barrier.Value(h);
    approx->dfdx(col) += scale * barrier.Derivative(h) * sign_[s];
    approx->dfdxx(col, col) += scale * barrier.SecondDerivative(h);
  }
}

JointVelocityLimitConstraint::JointVelocityLimitConstraint(std::string name,
                                                           const Vector12& max_velocity)
    : ConstraintTerm(std::move(name)) {
  for (int j = 0; j < 12; ++j) {
    if (std::isfinite(max_velocity(j))) {
      joint_[static_cast<std::size_t>(num_joints_)] = j;
      v_max_[static_cast<std::size_t>(num_joints_++)] = max_velocity(j);
    }
  }
}

int JointVelocityLimitConstraint::CalcNumRows(const NodeParams&) const { return 2 * num_joints_; }

void JointVelocityLimitConstraint::Calc(const NodeContext& node, bool jacobians,
                                        ConstraintValues* out) const {
  for (int i = 0; i < num_joints_; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const int col = idx::kJointVelocities + joint_[s];
    out->value(2 * i) = v_max_[s] - node.u(col);
    out->value(2 * i + 1) = v_max_[s] + node.u(col);
    if (jacobians) {
      out->dhdx.middleRows<2>(2 * i).setZero();
      out->dhdu.middleRows<2>(2 * i).setZero();
      out->dhdu(2 * i, col) = -1.0;
      out->dhdu(2 * i + 1, col) = 1.0;
    }
  }
  out->rows = 2 * num_joints_;
}

void JointVelocityLimitConstraint::AddBarrierApproximation(const NodeContext& node,
                                                           const RelaxedBarrier& barrier,
                                                           double scale, ConstraintValues*,
                                                           CostApproximation* approx) const {
  for (int i = 0; i < num_joints_; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const int col = idx::kJointVelocities + joint_[s];
    const double qd = node.u(col);
    const double h_upper = v_max_[s] - qd;
    const double h_lower = v_max_[s] + qd;
    approx->value += scale * (barrier.Value(h_upper) + barrier.Value(h_lower));
    approx->dfdu(col) += scale * (barrier.Derivative(h_lower) - barrier.Derivative(h_upper));
    approx->dfduu(col, col) +=
        scale * (barrier.SecondDerivative(h_upper) + barrier.SecondDerivative(h_lower));
  }
}

int FootPlacementConstraint::CalcNumRows(const NodeParams& params) const {
  int n = 0;
  for (std::size_t l = 0; l < kNumFeet; ++l) n += (params.contact[l] && params.has_region[l]) ? 4 : 0;
  return n;
}

void FootPlacementConstraint::Calc(const NodeContext& node, bool jacobians,
                                   ConstraintValues* out) const {
  int r = 0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    if (!(node.params.contact[l] && node.params.has_region[l])) continue;
    const FootholdRegion& region = node.params.region[l];
    out->value.segment<4>(r) = region.A * node.kin.p_WF[l] + region.b;
    if (jacobians) {
      out->dhdx.middleRows<4>(r).noalias() = region.A * node.kin.dp_WF_dx[l];
      out->dhdu.middleRows<4>(r).setZero();
    }
    r += 4;
  }
  out->rows = r;
}

SupportPolygonConstraint::SupportPolygonConstraint(std::string name, double margin)
    : ConstraintTerm(std::move(name)), alpha_(margin) {}

int SupportPolygonConstraint::CalcNumRows(const NodeParams& params) const {
  return params.support_polygon_excluded_leg >= 0 ? 3 : 0;
}

void SupportPolygonConstraint::Calc(const NodeContext& node, bool jacobians,
                                    ConstraintValues* out) const {
  const int excluded = node.params.support_polygon_excluded_leg;
  if (excluded < 0) {
    out->rows = 0;
    return;
  }
  const std::array<int, 3> tri = SupportTriangle(node.kin, excluded);
  const Vector2 r_xy = node.kin.r_com.head<2>();
  for (int k = 0; k < 3; ++k) {
    const auto ia = static_cast<std::size_t>(tri[static_cast<std::size_t>(k)]);
    const auto ib = static_cast<std::size_t>(tri[static_cast<std::size_t>((k + 1) % 3)]);
    const Vector2 a = node.kin.p_WF[ia].head<2>();
    const Vector2 e = node.kin.p_WF[ib].head<2>() - a;
    const Vector2 w = r_xy - a;
    const double L = e.norm();
    const double cross = model::Cross2(e, w);
    out->value(k) = cross / L - alpha_;  // model::CalcEdgeDistance, with its parts kept for dh
    if (jacobians) {
      // h = cross(e, w) / |e|: dh/dw = (-e_y, e_x)/L, dh/de = (w_y, -w_x)/L - cross e / L^3.
      const Vector2 dh_dw(-e.y() / L, e.x() / L);
      const Vector2 dh_de = Vector2(w.y(), -w.x()) / L - cross * e / (L * L * L);
      const Vector2 dh_da = -dh_de - dh_dw;
      out->dhdx.row(k) = dh_dw.transpose() * node.kin.dr_com_dx.topRows<2>() +
                         dh_de.transpose() * node.kin.dp_WF_dx[ib].topRows<2>() +
                         dh_da.transpose() * node.kin.dp_WF_dx[ia].topRows<2>();
      out->dhdu.row(k).setZero();
    }
  }
  out->rows = 3;
}

int ProbingForceConstraint::CalcNumRows(const NodeParams& params) const {
  return params.probing_force_leg >= 0 ? 6 : 0;
}

void ProbingForceConstraint::Calc(const NodeContext& node, bool jacobians,
                                  ConstraintValues* out) const {
  const int leg = node.params.probing_force_leg;
  if (leg < 0) {
    out->rows = 0;
    return;
  }
  const Vector3 e = node.u.segment<3>(idx::Force(leg)) - node.params.f_probe_W;
  out->value.segment<3>(0) = e;
  out->value.segment<3>(3) = -e;
  if (jacobians) {
    out->dhdx.topRows<6>().setZero();
    out->dhdu.topRows<6>().setZero();
    out->dhdu.block<3, 3>(0, idx::Force(leg)).setIdentity();
    out->dhdu.block<3, 3>(3, idx::Force(leg)) = -Matrix3::Identity();
  }
  out->rows = 6;
}

double CalcSupportPolygonDistance(const NodeKinematics& kin, int excluded_leg) {
  model::Triangle2 triangle;
  std::size_t corner = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    if (leg != excluded_leg) triangle[corner++] = kin.p_WF[static_cast<std::size_t>(leg)].head<2>();
  }
  return model::CalcSupportMargin(triangle, kin.r_com.head<2>());
}

}  // namespace surefoot::mpc
