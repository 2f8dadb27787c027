#pragma once
/// @file
/// Direct multiple shooting of an OptimalControlProblem as one sparse nonlinear program (NLP),
/// solver-independent: mpc/to/stride_optimizer.h hands it to Ipopt, tests check its derivatives.
///
/// Nodes k = 0..N at t_k = t0 + k h. Variables z = (x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N),
/// 48 N + 24 of them; x_0 is fixed to the initial state by equal bounds. The discretisation is the
/// SQP's (mpc/sqp/sqp_solver.h), so that both solve the same problem:
///   minimise   sum_{k<N} h L(x_k, u_k) + Phi(x_N)
///   subject to x_k + h f(x_k, u_k) - x_{k+1} = 0             (24 rows per interval)
///              the active equalities at nodes k < N           (= 0)
///              the hard inequalities (see InequalityTreatment) (>= 0)
/// where L is the sum of the active running costs plus the relaxed barriers of the inequalities
/// kept soft. Hard inequality terms whose rows are each affine in one variable (joint position
/// and velocity limits, the normal-force limit on level ground) become variable bounds. Hard
/// inequalities that depend on the state only are also imposed at x_N (the last touch-down of a
/// stride happens there) and never at x_0 (fixed: nothing can change them).
///
/// Derivatives: exact first derivatives of the cost and the constraints from the terms' analytic
/// Jacobians. The Hessian of the Lagrangian (see TranscriptionHessian) is either exact, by forward
/// differences of those analytic first derivatives node by node, or the cost's Gauss-Newton
/// Hessian. Sparsity patterns are computed once per kind of node (contacts, regions, probing
/// flags, active terms) from random linearisations, and kept across Setups.

#include <random>
#include <string>
#include <vector>

#include "mpc/ocp/problem.h"

namespace surefoot::mpc {

/// How the problem's inequalities enter the NLP. A value.
struct InequalityTreatment {
  /// false: every inequality is a relaxed barrier in the cost (the SQP's NLP exactly).
  bool hard = true;
  /// With hard = true, the inequalities kept soft (relaxed barriers) by name. The paper keeps the
  /// two probing constraints soft because they oppose each other (Sec. II-C).
  std::vector<std::string> soft_names{std::string(term_names::kSupportPolygon),
                                      std::string(term_names::kProbingForce)};
};

/// Which Hessian of the Lagrangian the transcription provides.
enum class TranscriptionHessian {
  kExact,        ///< obj_factor Hess(cost) + sum lambda_i Hess(g_i), by differences of the gradients
  kGaussNewton,  ///< obj_factor times the cost's Gauss-Newton Hessian, no constraint curvature
  kNone,         ///< none (the solver approximates it, e.g. L-BFGS)
};

/// An identity: holds the problem by const reference (it must outlive the transcription and stay
/// unchanged between Setup and the end of the solve). Not thread-safe; not real-time (Setup
/// allocates; the evaluations do not).
class StrideTranscription {
 public:
  static constexpr int kNodeVariables = kStateDim + kInputDim;  // 48
  static constexpr double kInfinity = 2e19;  ///< "no bound" (Ipopt treats >= 1e19 as infinite)

  StrideTranscription(const OptimalControlProblem& problem, const InequalityTreatment& treatment,
                      TranscriptionHessian hessian = TranscriptionHessian::kExact);
  StrideTranscription(const StrideTranscription&) = delete;
  StrideTranscription& operator=(const StrideTranscription&) = delete;

  /// Samples the plan at the N + 1 node times, sizes the rows, finds the bounds and the sparsity
  /// patterns; the initial guess is the references (x_0 = x0). Throws std::invalid_argument
  /// when num_intervals < 1, h is not > 0 and finite, or t0 or x0 is not finite.
  void Setup(double t0, const StateVector& x0, int num_intervals, double h);

  TranscriptionHessian hessian() const { return hessian_; }
  /// Whether the exact Hessian's gradient differences evaluate the costs by CostTerm::AddGradient
  /// (default) or by their full quadratic approximations (the same gradients, slower).
  void set_gradient_only_costs(bool on) { gradient_only_costs_ = on; }
  bool gradient_only_costs() const { return gradient_only_costs_; }
  int num_intervals() const { return num_intervals_; }
  double interval() const { return h_; }
  double time(int k) const { return t0_ + k * h_; }
  const NodeParams& params(int k) const { return params_[static_cast<std::size_t>(k)]; }
  int num_variables() const { return kNodeVariables * num_intervals_ + kStateDim; }
  int num_constraints() const { return num_constraints_; }
  int num_jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  int num_hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  /// Kinds of node seen so far (each has its own patterns).
  int num_node_kinds() const { return static_cast<int>(kinds_.size()); }
  /// Offsets of x_k and u_k in z.
  static int StateOffset(int k) { return kNodeVariables * k; }
  static int InputOffset(int k) { return kNodeVariables * k + kStateDim; }

  /// Bounds of z and of the constraints (arrays of num_variables() / num_constraints()).
  void GetBounds(double* z_lower, double* z_upper, double* g_lower, double* g_upper) const;
  /// The initial guess: the references at every node (x_0 = x0, inputs u_ref).
  void GetInitialGuess(double* z) const;
  /// Sparsity (row, column) of the constraint Jacobian and of the lower triangle of the Hessian,
  /// zero-based, in the order of the value arrays.
  void GetJacobianStructure(int* rows, int* cols) const;
  void GetHessianStructure(int* rows, int* cols) const;

  /// Sets the point z (num_variables() values) for the evaluations below, which compute lazily and
  /// cache until the next SetPoint.
  void SetPoint(const double* z);
  double CalcCost();
  void CalcCostGradient(double* gradient);
  void CalcConstraints(double* g);
  void CalcConstraintJacobian(double* values);
  /// The Hessian of obj_factor cost + lambda' g (lambda: num_constraints() multipliers; unused
  /// by the Gauss-Newton Hessian), lower triangle. Precondition: hessian() != kNone.
  void CalcHessian(double obj_factor, const double* lambda, double* values);

  /// Which node, term and row a constraint row is, e.g. "node 12 (t = 1.2 s) friction_cone row 2"
  /// or "node 3 (t = 0.3 s) dynamics row 5", for reports. Precondition: 0 <= row < num_constraints().
  std::string DescribeConstraint(int row) const;

  /// The state x_k and input u_k of a point z.
  static StateVector StateOf(const double* z, int k);
  static InputVector InputOf(const double* z, int k);

 private:
  using NodeGradient = Eigen::Matrix<double, kNodeVariables, 1>;

  // A constraint term of the problem and how this transcription uses it.
  struct TermUse {
    const ConstraintTerm* term = nullptr;
    const RelaxedBarrier* barrier = nullptr;  // inequalities only
    bool equality = false;
    bool soft = false;             // a barrier in the cost
    bool bound_candidate = false;  // hard inequality: tried as variable bounds
  };
  // An active general constraint block (one term) at one node.
  struct Block {
    int term_use = 0;
    int row = 0;  // first global row
    int rows = 0;
  };
  // The patterns shared by all nodes of one kind (local indices r * 48 + c).
  struct NodeKind {
    std::vector<int> signature;
    std::vector<int> dyn_local;                 // [I + hA | hB], k < N
    std::vector<std::vector<int>> block_local;  // per block
    std::vector<int> hess_local;                // lower triangle
    // Exact Hessian by differences: columns perturbed together per evaluation, and for each
    // Hessian entry the evaluation, the row of the gradient difference and the column whose step
    // divides it.
    std::vector<std::vector<int>> groups;
    std::vector<int> fd_eval, fd_row, fd_col;
  };
  struct Node {
    int kind = 0;
    int dyn_row = -1;  // first of the 24 dynamics rows (k < N)
    int block_begin = 0, block_end = 0;
    int jac_begin = 0;
    int hess_begin = 0;
    std::vector<int> costs;       // indices into problem_.costs (final_costs at k = N)
    std::vector<int> soft_terms;  // indices into term_uses_
  };

  void ClassifyTerms();
  void BuildNode(int k);
  bool TryAsBounds(int k, const TermUse& use);
  int FindOrMakeKind(int k, const std::vector<int>& signature);
  void MakePatterns(int k, NodeKind* kind);
  NodeParams RandomizedParams(const NodeParams& p);
  void SamplePoint(const NodeParams& p, bool terminal, StateVector* x, InputVector* u);
  void EvaluateValues();
  void EvaluateDerivatives();
  void LinearizeNode(int k, bool derivatives);
  // Gradient of obj_factor * (node cost) + lambda' (node constraints) with respect to (x_k, u_k),
  // without the constant identity blocks of the dynamics.
  NodeGradient CalcNodeLagrangianGradient(int k, const NodeParams& p, const StateVector& x,
                                          const InputVector& u, double obj_factor,
                                          const double* lambda);

  const OptimalControlProblem& problem_;
  InequalityTreatment treatment_;
  TranscriptionHessian hessian_;
  bool gradient_only_costs_ = true;
  std::vector<TermUse> term_uses_;
  std::vector<NodeKind> kinds_;
  std::mt19937 rng_;

  double t0_ = 0.0;
  double h_ = 0.0;
  int num_intervals_ = 0;
  int num_constraints_ = 0;
  StateVector x0_ = StateVector::Zero();
  std::vector<NodeParams> params_;
  std::vector<Node> nodes_;
  std::vector<Block> blocks_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<double> z_lower_, z_upper_, g_lower_, g_upper_;

  // The current point and its cached evaluations.
  std::vector<double> z_;
  bool values_valid_ = false;
  bool derivatives_valid_ = false;
  double cost_ = 0.0;
  std::vector<double> g_;
  std::vector<double> gradient_;
  std::vector<double> jac_values_;
  std::vector<double> hess_values_;  // Gauss-Newton, unscaled

  // Scratch of one node's evaluation.
  NodeKinematics kin_;
  StateMatrix dfdx_;
  StateInputMatrix dfdu_;
  CostApproximation cost_approx_;
  ConstraintValues constraint_;
  Eigen::Matrix<double, kNodeVariables, kNodeVariables> fd_diff_;
};

}  // namespace surefoot::mpc
