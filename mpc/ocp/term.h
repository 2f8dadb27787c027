#pragma once
/// @file
/// The small interface every cost and constraint term shares (OCS2's StateInputCost /
/// StateInputConstraint): a name, an activity along the horizon, a value and a first- or
/// second-order approximation at one node. Terms are identities (non-copyable), owned by the
/// OptimalControlProblem; they hold only parameters, never per-node state, so that one problem
/// can serve several solvers. None of the per-node calls allocates, locks or throws.

#include <array>
#include <string>
#include <string_view>

#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "mpc/ocp/relaxed_barrier.h"
#include "mpc/ocp/types.h"

namespace surefoot::mpc {

/// What a term sees at one node. For the terminal node u is zero and kin was computed with it.
struct NodeContext {
  const NodeParams& params;
  const StateVector& x;
  const InputVector& u;
  const NodeKinematics& kin;
};

/// When a term is on along the horizon: a switch and, optionally, time windows [begin, end) in
/// absolute time outside which it is off. A value with fixed capacity.
class Activity {
 public:
  static constexpr int kMaxWindows = 8;
  void SetEnabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }
  /// Restricts the term to [t_begin, t_end) (in addition to earlier windows). Throws
  /// std::invalid_argument when t_end <= t_begin or when kMaxWindows are already set.
  void AddWindow(double t_begin, double t_end);
  void ClearWindows() { num_windows_ = 0; }
  /// Enabled, and inside a window when there are any.
  bool IsActiveAt(double t) const;

 private:
  bool enabled_ = true;
  std::array<double, 2 * kMaxWindows> windows_{};
  int num_windows_ = 0;
};

/// A quadratic model of a scalar function l(x, u) at one node:
/// l(x + dx, u + du) ~ value + dfdx' dx + dfdu' du + 1/2 dx' dfdxx dx + du' dfdux dx + 1/2 du' dfduu du.
struct CostApproximation {
  double value = 0.0;
  StateVector dfdx = StateVector::Zero();
  InputVector dfdu = InputVector::Zero();
  StateMatrix dfdxx = StateMatrix::Zero();
  InputStateMatrix dfdux = InputStateMatrix::Zero();
  InputMatrix dfduu = InputMatrix::Zero();
  void SetZero();
};

/// The rows of a vector constraint h(x, u) at one node (= 0 for equalities, >= 0 for
/// inequalities) and, when asked, its Jacobians. Fixed capacity kMaxRows; `rows` are in use.
struct ConstraintValues {
  static constexpr int kMaxRows = 24;
  int rows = 0;
  Eigen::Matrix<double, kMaxRows, 1> value = Eigen::Matrix<double, kMaxRows, 1>::Zero();
  Eigen::Matrix<double, kMaxRows, kStateDim> dhdx = Eigen::Matrix<double, kMaxRows, kStateDim>::Zero();
  Eigen::Matrix<double, kMaxRows, kInputDim> dhdu = Eigen::Matrix<double, kMaxRows, kInputDim>::Zero();
};

/// A cost term l(x, u) >= 0, integrated over time by the solver.
class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  CostTerm(const CostTerm&) = delete;
  CostTerm& operator=(const CostTerm&) = delete;

  const std::string& name() const { return name_; }
  Activity& activity() { return activity_; }
  const Activity& activity() const { return activity_; }

  virtual double CalcValue(const NodeContext& node) const = 0;
  /// Adds `scale` times the value, gradient and Gauss-Newton Hessian to *approx. Needs the
  /// kinematics with derivatives.
  virtual void AddQuadraticApproximation(const NodeContext& node, double scale,
                                         CostApproximation* approx) const = 0;
  /// Adds `scale` times the value and the gradient only (value, dfdx, dfdu of *approx; the
  /// Hessian blocks may be left as they are): for callers that need no Hessian, such as the
  /// stride TO's Hessian by differences of gradients. Terms that override it compute the value
  /// and gradient with the same operations as their AddQuadraticApproximation, so the two agree
  /// to the bit. The default is AddQuadraticApproximation.
  virtual void AddGradient(const NodeContext& node, double scale, CostApproximation* approx) const {
    AddQuadraticApproximation(node, scale, approx);
  }

 private:
  std::string name_;
  Activity activity_;
};

/// A vector constraint h(x, u) (= 0 or >= 0: the problem's list says which). The number of rows
/// may change with the node (mode, probing), never beyond max_rows().
class ConstraintTerm {
 public:
  explicit ConstraintTerm(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintTerm() = default;
  ConstraintTerm(const ConstraintTerm&) = delete;
  ConstraintTerm& operator=(const ConstraintTerm&) = delete;

  const std::string& name() const { return name_; }
  Activity& activity() { return activity_; }
  const Activity& activity() const { return activity_; }

  /// Upper bound of the rows at any node (<= ConstraintValues::kMaxRows).
  virtual int max_rows() const = 0;
  /// Rows at a node with these parameters (0 where the term does not apply), without x or u: an
  /// NLP solver can size its sparsity pattern from the plan alone.
  virtual int CalcNumRows(const NodeParams& params) const = 0;
  /// Writes rows and values; with `jacobians` also dhdx and dhdu (then needs the kinematics with
  /// derivatives). Rows are exactly CalcNumRows(node.params).
  virtual void Calc(const NodeContext& node, bool jacobians, ConstraintValues* out) const = 0;
  /// Whether h depends on x / on u at all (lets the barrier skip zero blocks).
  virtual bool depends_on_state() const { return true; }
  virtual bool depends_on_input() const { return true; }
  /// As a soft inequality: adds `scale` times sum_rows B(h_r), its gradient and the Gauss-Newton
  /// Hessian sum_rows B''(h_r) grad h_r grad h_r' to *approx (B'' > 0: positive semidefinite).
  /// The default works from Calc's Jacobians in `scratch`; terms with sparser rows may override.
  virtual void AddBarrierApproximation(const NodeContext& node, const RelaxedBarrier& barrier,
                                       double scale, ConstraintValues* scratch,
                                       CostApproximation* approx) const;
  /// scale * sum_rows B(h_r).
  double CalcBarrierValue(const NodeContext& node, const RelaxedBarrier& barrier, double scale,
                          ConstraintValues* scratch) const;

 private:
  std::string name_;
  Activity activity_;
};

}  // namespace surefoot::mpc
