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
/// kept soft. Inequalities whose rows are affine in one variable each (joint position and
/// velocity limits) become variable bounds when hard. Hard inequalities that depend on the state
/// only are also imposed at x_N (the last touch-down of a stride happens there) and never at x_0
/// (fixed, nothing can change them).
///
/// Derivatives: exact first derivatives of the cost and the constraints from the terms' analytic
/// Jacobians; the Hessian of the Lagrangian is approximated by the cost's Gauss-Newton Hessian (the
/// terms' second-order approximations, as the SQP uses; no constraint curvature). The sparsity
/// patterns are computed once per Setup from two seeded random linearisations of every node.

#include <random>
#include <string>
#include <vector>

#include "mpc/ocp/problem.h"

namespace surefoot::mpc {

/// How the problem's inequalities enter the NLP.
struct InequalityTreatment {
  /// false: every inequality is a relaxed barrier in the cost (the SQP's NLP exactly).
  bool hard = true;
  /// With hard = true, the inequalities kept soft (relaxed barriers) by name. The paper keeps the
  /// two probing constraints soft because they oppose each other (Sec. II-C).
  std::vector<std::string> soft_names{std::string(term_names::kSupportPolygon),
                                      std::string(term_names::kProbingForce)};
};

/// An identity: holds the problem by const reference (it must outlive the transcription and stay
/// unchanged between Setup and the end of the solve). Not thread-safe; not real-time (Setup
/// allocates; the evaluations do not).
class StrideTranscription {
 public:
  static constexpr int kNodeVariables = kStateDim + kInputDim;  // 48
  static constexpr double kInfinity = 2e19;  ///< "no bound" (Ipopt treats >= 1e19 as infinite)

  StrideTranscription(const OptimalControlProblem& problem, const InequalityTreatment& treatment);
  StrideTranscription(const StrideTranscription&) = delete;
  StrideTranscription& operator=(const StrideTranscription&) = delete;

  /// Samples the plan at the N + 1 node times, sizes the rows and computes the sparsity patterns
  /// and the bounds; the initial guess is the references (x_0 = x0). Throws std::invalid_argument
  /// when num_intervals < 1, h is not > 0 and finite, or x0 is not finite.
  void Setup(double t0, const StateVector& x0, int num_intervals, double h);

  int num_intervals() const { return num_intervals_; }
  double interval() const { return h_; }
  double time(int k) const { return t0_ + k * h_; }
  const NodeParams& params(int k) const { return params_[static_cast<std::size_t>(k)]; }
  int num_variables() const { return kNodeVariables * num_intervals_ + kStateDim; }
  int num_constraints() const { return num_constraints_; }
  int num_jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  int num_hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  /// Offsets of x_k and u_k in z.
  static int StateOffset(int k) { return kNodeVariables * k; }
  static int InputOffset(int k) { return kNodeVariables * k + kStateDim; }

  /// Bounds of z and of the constraints (arrays of num_variables() / num_constraints()).
  void GetBounds(double* z_lower, double* z_upper, double* g_lower, double* g_upper) const;
  /// The initial guess: references at every node, x_0 = x0, inputs u_ref (a feasible-ish start).
  void GetInitialGuess(double* z) const;
  /// Sparsity (row, column) of the constraint Jacobian and of the lower triangle of the Hessian,
  /// zero-based, in the order the value arrays use.
  void GetJacobianStructure(int* rows, int* cols) const;
  void GetHessianStructure(int* rows, int* cols) const;

  /// Sets the point z (num_variables() values) for the evaluations below, which compute lazily and
  /// cache until the next SetPoint.
  void SetPoint(const double* z);
  double CalcCost();
  void CalcCostGradient(double* gradient);
  void CalcConstraints(double* g);
  void CalcConstraintJacobian(double* values);
  /// obj_factor times the Gauss-Newton Hessian of the cost (lower triangle).
  void CalcHessian(double obj_factor, double* values);

  /// The state x_k and input u_k of a point z.
  static StateVector StateOf(const double* z, int k);
  static InputVector InputOf(const double* z, int k);

 private:
  // A constraint term of the problem and how this transcription uses it.
  struct TermUse {
    const ConstraintTerm* term = nullptr;
    const RelaxedBarrier* barrier = nullptr;  // inequalities only
    bool equality = false;
    bool soft = false;        // a barrier in the cost
    bool bound_candidate = false;  // hard, affine in one variable per row: tried as bounds
  };
  // An active general constraint block at one node.
  struct Block {
    int term_use = 0;   // index into term_uses_
    int row = 0;        // first global row
    int rows = 0;
    int entry_begin = 0;  // into the Jacobian arrays
    int entry_end = 0;
  };
  // What one node contributes.
  struct Node {
    int dyn_row = -1;          // first of the 24 dynamics rows (k < N)
    int dyn_entry_begin = 0;   // entries of [I + hA | hB] (local columns 0..47)
    int dyn_entry_end = 0;     // then 24 entries of -I on x_{k+1}
    int block_begin = 0;       // into blocks_
    int block_end = 0;
    int hess_entry_begin = 0;
    int hess_entry_end = 0;
    std::vector<int> costs;        // indices into problem_.costs (or final_costs at k = N)
    std::vector<int> soft_terms;   // indices into term_uses_
  };

  void ClassifyTerms();
  void BuildNode(int k, std::mt19937* rng);
  bool TryAsBounds(int k, const TermUse& use, std::mt19937* rng);
  void EvaluateValues();
  void EvaluateDerivatives();
  void LinearizeNode(int k, bool derivatives);

  const OptimalControlProblem& problem_;
  InequalityTreatment treatment_;
  std::vector<TermUse> term_uses_;

  double t0_ = 0.0;
  double h_ = 0.0;
  int num_intervals_ = 0;
  int num_constraints_ = 0;
  StateVector x0_ = StateVector::Zero();
  std::vector<NodeParams> params_;
  std::vector<Node> nodes_;
  std::vector<Block> blocks_;
  std::vector<int> jac_rows_, jac_cols_;      // global, for the solver
  std::vector<int> jac_local_;                // local (row * 48 + column), or -1 for the -I entries
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> hess_local_;               // local (row * 48 + column) in the node's 48 x 48 block
  std::vector<double> z_lower_, z_upper_, g_lower_, g_upper_;

  // The current point and its cached evaluations.
  std::vector<double> z_;
  bool values_valid_ = false;
  bool derivatives_valid_ = false;
  double cost_ = 0.0;
  std::vector<double> g_;
  std::vector<double> gradient_;
  std::vector<double> jac_values_;
  std::vector<double> hess_values_;

  // Scratch of one node's evaluation.
  NodeKinematics kin_;
  StateMatrix dfdx_;
  StateInputMatrix dfdu_;
  CostApproximation cost_approx_;
  ConstraintValues constraint_;
};

}  // namespace surefoot::mpc
