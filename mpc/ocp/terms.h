#pragma once
/// @file
/// The cost and constraint terms of the paper's problem (Sec. II-B 4-5, II-C). Costs are
/// quadratic tracking terms with Gauss-Newton Hessians; constraints give exact first derivatives.
/// Which list a constraint goes in (equality, or inequality with a relaxed barrier) is the
/// problem's choice (mpc/ocp/problem.h).

#include <array>

#include "mpc/ocp/relaxed_barrier.h"
#include "mpc/ocp/term.h"

namespace surefoot::mpc {

// ---------------------------------------------------------------------------------------------
// Costs
// ---------------------------------------------------------------------------------------------

/// 1/2 |x - x_ref|^2_Q, Q diagonal (>= 0). The Euler angles are compared componentwise.
class StateTrackingCost final : public CostTerm {
 public:
  StateTrackingCost(std::string name, const StateVector& q_diagonal);
  double CalcValue(const NodeContext& node) const override;
  void AddQuadraticApproximation(const NodeContext& node, double scale,
                                 CostApproximation* approx) const override;

 private:
  StateVector q_;
};

/// 1/2 |u - u_ref|^2_R, R diagonal (> 0 keeps the QP's input Hessian positive definite).
class InputTrackingCost final : public CostTerm {
 public:
  InputTrackingCost(std::string name, const InputVector& r_diagonal);
  double CalcValue(const NodeContext& node) const override;
  void AddQuadraticApproximation(const NodeContext& node, double scale,
                                 CostApproximation* approx) const override;

 private:
  InputVector r_;
};

/// sum over the feet of 1/2 w |p_WF(x) - p_WF_ref|^2 (stance feet: their foothold; swing feet:
/// the swing spline).
class FootPositionTrackingCost final : public CostTerm {
 public:
  FootPositionTrackingCost(std::string name, double weight);
  double CalcValue(const NodeContext& node) const override;
  void AddQuadraticApproximation(const NodeContext& node, double scale,
                                 CostApproximation* approx) const override;
  void AddGradient(const NodeContext& node, double scale,
                   CostApproximation* approx) const override;

 private:
  double w_;
};

/// sum over the feet of 1/2 w |v_WF(x, u) - v_WF_ref|^2.
class FootVelocityTrackingCost final : public CostTerm {
 public:
  FootVelocityTrackingCost(std::string name, double weight);
  double CalcValue(const NodeContext& node) const override;
  void AddQuadraticApproximation(const NodeContext& node, double scale,
                                 CostApproximation* approx) const override;
  void AddGradient(const NodeContext& node, double scale,
                   CostApproximation* approx) const override;

 private:
  double w_;
};

// ---------------------------------------------------------------------------------------------
// Equality constraints (h = 0)
// ---------------------------------------------------------------------------------------------

/// Stance feet do not move, and along the surface normal they are held on their foothold's plane
/// (OCS2's zero-velocity constraint with its positionErrorGain):
///   v_WF + k_p n n.(p_WF - p_WF_ref) = 0,
/// three rows per stance foot. Without the feedback (k_p = 0) explicit Euler lets a stance foot
/// creep off the ground by the second-order terms of the kinematics, about 3 mm over a 4 s stride
/// at 0.1 s steps. The tangential position is not fed back: it is the optimised foothold.
class StanceFootVelocityConstraint final : public ConstraintTerm {
 public:
  /// position_error_gain k_p >= 0, 1/s (kFootPositionErrorGain in MakeLocomotionProblem).
  StanceFootVelocityConstraint(std::string name, double position_error_gain)
      : ConstraintTerm(std::move(name)), k_p_(position_error_gain) {}
  int max_rows() const override { return 12; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;

 private:
  double k_p_;
};

/// Swing feet carry no force: f_i = 0, three rows per swing foot.
class SwingZeroForceConstraint final : public ConstraintTerm {
 public:
  explicit SwingZeroForceConstraint(std::string name) : ConstraintTerm(std::move(name)) {}
  int max_rows() const override { return 12; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
};

/// Swing feet follow the reference along the surface normal, with feedback on the position error
/// (OCS2's NormalVelocityConstraint with its positionErrorGain):
///   n.(v_WF - v_WF_ref) + k_p n.(p_WF - p_WF_ref) = 0,
/// one row per swing foot; the tangential motion stays free for the foothold optimisation.
/// Without the feedback (k_p = 0) explicit Euler integrates the reference velocity with a drift
/// of about 0.2 m/s times the time step (the lift-off velocity is sampled, the touch-down one is
/// not) plus the kinematics' second-order terms, so the foot lands above the ground: about 3 cm
/// at the TO's 0.1 s, 3 mm at the MPC's 0.015 s.
class SwingNormalVelocityConstraint final : public ConstraintTerm {
 public:
  /// position_error_gain k_p >= 0, 1/s (kFootPositionErrorGain in MakeLocomotionProblem).
  SwingNormalVelocityConstraint(std::string name, double position_error_gain)
      : ConstraintTerm(std::move(name)), k_p_(position_error_gain) {}
  int max_rows() const override { return 4; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;

 private:
  double k_p_;
};

// ---------------------------------------------------------------------------------------------
// Inequality constraints (h >= 0)
// ---------------------------------------------------------------------------------------------

/// The smooth friction cone of stance feet (OCS2's form): mu_c f_n - sqrt(|f_t|^2 + eps) >= 0
/// with f_n = n.f and f_t = f - f_n n about the surface normal n. One row per stance foot.
/// Its barrier Hessian keeps the cone's own curvature B'(h) d2h/df2 (positive semidefinite, as
/// h is concave and B' < 0, and OCS2 keeps it too): without it the tangential forces have almost
/// no curvature near the cone's axis and the SQP steps oscillate.
class FrictionConeConstraint final : public ConstraintTerm {
 public:
  /// friction_coefficient > 0; regularization eps > 0 (N^2) smooths the apex.
  FrictionConeConstraint(std::string name, double friction_coefficient, double regularization);
  int max_rows() const override { return 4; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_state() const override { return false; }
  void AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier, double scale,
                               ConstraintValues* scratch, CostApproximation* approx) const override;

 private:
  double mu_c_;
  double eps_;
};

/// Upper contact-force limit of stance feet: f_max - n.f >= 0 (f_n >= 0 is the friction cone's).
class ContactForceLimitConstraint final : public ConstraintTerm {
 public:
  ContactForceLimitConstraint(std::string name, double max_normal_force);
  int max_rows() const override { return 4; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_state() const override { return false; }
  /// One 3x3 block per stance foot.
  void AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier, double scale,
                               ConstraintValues* scratch, CostApproximation* approx) const override;

 private:
  double f_max_;
};

/// Joint position limits q - lower >= 0 and upper - q >= 0, for the finite limits only.
class JointPositionLimitConstraint final : public ConstraintTerm {
 public:
  JointPositionLimitConstraint(std::string name, const Vector12& lower, const Vector12& upper);
  int max_rows() const override { return 24; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_input() const override { return false; }
  /// Diagonal Hessian: one joint per row.
  void AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier, double scale,
                               ConstraintValues* scratch, CostApproximation* approx) const override;

 private:
  std::array<int, 24> joint_{};   // row -> joint
  std::array<double, 24> sign_{}; // +1: q - bound, -1: bound - q
  std::array<double, 24> bound_{};
  int rows_ = 0;
};

/// Joint velocity limits v_max - qd >= 0 and v_max + qd >= 0, for the finite limits only.
class JointVelocityLimitConstraint final : public ConstraintTerm {
 public:
  JointVelocityLimitConstraint(std::string name, const Vector12& max_velocity);
  int max_rows() const override { return 24; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_state() const override { return false; }
  /// Diagonal Hessian: one joint velocity per row.
  void AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier, double scale,
                               ConstraintValues* scratch, CostApproximation* approx) const override;

 private:
  std::array<int, 12> joint_{};
  std::array<double, 12> v_max_{};
  int num_joints_ = 0;
};

/// Foot placement: A p_WF + b >= 0 (four rows) for each stance foot whose touch-down has a safe
/// region; none where the plan has no region (blind, or no map).
class FootPlacementConstraint final : public ConstraintTerm {
 public:
  explicit FootPlacementConstraint(std::string name) : ConstraintTerm(std::move(name)) {}
  int max_rows() const override { return 16; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_input() const override { return false; }
};

/// Support polygon of the non-probing legs (paper eq. 7): the CoM projection r_xy lies at least
/// alpha inside each edge of the triangle of the other three feet, A_s r_xy + b_s - alpha >= 0,
/// one row per edge (signed distance to the edge). The feet come from the full kinematics of
/// (q_b, q_j). Active where NodeParams::support_polygon_excluded_leg >= 0.
class SupportPolygonConstraint final : public ConstraintTerm {
 public:
  SupportPolygonConstraint(std::string name, double margin);
  int max_rows() const override { return 3; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_input() const override { return false; }

 private:
  double alpha_;
};

/// Probing force f_i = f_i^p during the probing stance (paper eq. 8), written as the two-sided
/// inequality f_i - f^p >= 0 and f^p - f_i >= 0 (six rows): under a relaxed barrier the pair is a
/// soft tracking penalty, quadratic about f^p with curvature 2 mu / delta^2, as the paper's soft
/// constraint with (mu, delta) = (0.7, 0.7).
class ProbingForceConstraint final : public ConstraintTerm {
 public:
  explicit ProbingForceConstraint(std::string name) : ConstraintTerm(std::move(name)) {}
  int max_rows() const override { return 6; }
  int CalcNumRows(const NodeParams& params) const override;
  void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const override;
  bool depends_on_state() const override { return false; }
};

/// Signed distance (m) of the CoM projection to the support polygon of the three feet other than
/// `excluded_leg`: > 0 inside, the minimum over the edges (model::CalcSupportMargin; -infinity
/// for a degenerate triangle). For reports and tests.
double CalcSupportPolygonDistance(const NodeKinematics& kin, int excluded_leg);

}  // namespace surefoot::mpc
