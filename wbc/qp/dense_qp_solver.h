#pragma once
/// @file
/// A small dense solver for strictly convex quadratic programs,
///
///     minimize    1/2 x^T H x + g^T x
///     subject to  A_eq x  = b_eq
///                 A_in x >= b_in,
///
/// by the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983), with the
/// factorisation updates of quadprog (Turlach) / eiquadprog (Di Gaspero). It exists because
/// Debian 12 packages none of qpOASES, OSQP, ProxQP or eiquadprog. It is meant for the WBC's
/// force-distribution QP (up to 12 variables, 6 equalities, about 24 inequalities) and other
/// problems of that size.
///
/// The method starts from the unconstrained minimum -H^-1 g and adds violated constraints one at a
/// time, keeping the current point optimal on the active set with non-negative multipliers, so it
/// needs no feasible starting point, detects infeasibility, and ends in a finite number of
/// active-set changes.
///
/// Real-time: the constructor allocates every workspace; Solve allocates nothing, locks nothing and
/// throws nothing. Problems smaller than the capacity given at construction are solved in the same
/// workspaces (e.g. three stance legs instead of four).

#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

namespace surefoot::wbc {

/// Outcome of DenseQpSolver::Solve.
enum class QpStatus : std::uint8_t {
  kOk = 0,              ///< optimal: x, multipliers and active set are valid
  kInfeasible,          ///< no point satisfies the constraints
  kMaxIterations,       ///< QpSettings::max_iterations active-set changes were not enough
  kNotPositiveDefinite, ///< H is not (numerically) positive definite
  kNonFiniteInput,      ///< a NaN or infinity in H, g, A_eq, b_eq, A_in or b_in
  kNumericalFailure,    ///< the iteration broke down (a non-finite iterate)
};

/// Lower-case name of a status, for logs ("ok", "infeasible", ...).
std::string_view ToString(QpStatus status);

/// Solver parameters: a value.
struct QpSettings {
  /// Upper bound on active-set changes (constraints added or dropped) per Solve, > 0. The dual
  /// method needs a few per active constraint; the bound caps a real-time caller's worst case.
  int max_iterations = 200;
  /// A constraint counts as satisfied when its residual is at least
  /// -feasibility_tolerance * (1 + |b_i| + |a_i| |x|) (a_i the row, |.| Euclidean norms); > 0.
  double feasibility_tolerance = 1e-9;
};

/// Dense Goldfarb-Idnani QP solver with workspaces sized once at construction. A value (copyable;
/// a copy allocates); one instance per thread.
///
/// Results (x, multipliers, active set, objective, iterations) are those of the last Solve. The
/// multipliers follow H x + g = A_eq^T y_eq + A_in^T lambda_in with lambda_in >= 0 and
/// lambda_in_i = 0 for every inactive inequality.
class DenseQpSolver {
 public:
  /// Workspaces for problems of up to `max_variables` variables (> 0), `max_equalities` (>= 0)
  /// and `max_inequalities` (>= 0) constraints. Throws std::invalid_argument naming the offending
  /// size or setting.
  DenseQpSolver(int max_variables, int max_equalities, int max_inequalities,
                const QpSettings& settings = {});

  /// Solves the QP from scratch (a cold start).
  ///
  /// Sizes: H n x n symmetric (only its lower triangle is used), g n, A_eq m_eq x n, b_eq m_eq,
  /// A_in m_in x n, b_in m_in; n > 0 and n, m_eq, m_in within the capacity. Sizes that disagree with
  /// each other or exceed the capacity are a programmer error: the process aborts with a message.
  /// Pass column-major matrices (fixed-size or dynamic, or blocks of them); anything else would
  /// make Eigen::Ref copy it, which allocates. Linearly dependent but consistent equalities are
  /// accepted (the redundant ones get multiplier 0). Real-time safe.
  QpStatus Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                 const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                 const Eigen::Ref<const Eigen::VectorXd>& b_in);

  /// As above, warm-started from a guess of at most m_in active inequalities (indices of A_in rows),
  /// e.g. this solver's own active_set() from the previous cycle. Each guess is first imposed as an
  /// equality; ones that are linearly dependent or repeated are skipped, and ones whose multiplier
  /// comes out negative are dropped before the dual iteration continues, so a wrong guess costs
  /// iterations but never the answer. An index outside [0, m_in) is a programmer error (abort).
  QpStatus Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                 const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                 const Eigen::Ref<const Eigen::VectorXd>& b_in,
                 std::span<const int> initial_active_set);

  /// Status of the last Solve.
  QpStatus status() const { return status_; }
  /// Minimiser, size n. Valid when status() is kOk; after kMaxIterations it is the last iterate
  /// (optimal on its active set, possibly violating other constraints).
  Eigen::VectorBlock<const Eigen::VectorXd> x() const { return x_.head(n_); }
  /// Equality multipliers y_eq, size m_eq (0 for a redundant equality).
  Eigen::VectorBlock<const Eigen::VectorXd> y_eq() const { return y_eq_.head(m_eq_); }
  /// Inequality multipliers lambda_in, size m_in, >= 0.
  Eigen::VectorBlock<const Eigen::VectorXd> lambda_in() const { return lambda_in_.head(m_in_); }
  /// Indices (rows of A_in) of the active inequalities, in the order they entered the active set.
  std::span<const int> active_set() const {
    return {active_out_.data(), static_cast<std::size_t>(num_active_out_)};
  }
  /// Objective 1/2 x^T H x + g^T x at x().
  double objective() const { return objective_; }
  /// Active-set changes (constraints added or dropped) the last Solve made.
  int iterations() const { return iterations_; }

  int max_variables() const { return static_cast<int>(capacity_n_); }
  int max_equalities() const { return static_cast<int>(capacity_eq_); }
  int max_inequalities() const { return static_cast<int>(capacity_in_); }
  const QpSettings& settings() const { return settings_; }

 private:
  using Index = Eigen::Index;

  QpStatus SolveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H,
                     const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                     const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                     const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                     const Eigen::Ref<const Eigen::VectorXd>& b_in, Index num_guess);
  bool FactorHessian(const Eigen::Ref<const Eigen::MatrixXd>& H);
  // d_ := J^T np_; returns true when np_ is (numerically) a combination of the active normals.
  bool CalcStepData();
  void AddToActiveSet(int constraint);
  void DropFromActiveSet(Index position);
  void CalcActiveSetOptimum(const Eigen::Ref<const Eigen::VectorXd>& g,
                            const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                            const Eigen::Ref<const Eigen::VectorXd>& b_in);
  void LoadNormal(const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                  const Eigen::Ref<const Eigen::MatrixXd>& A_in, int constraint);
  double Tolerance(double b, double row_norm, double x_norm) const;
  void Finish(const Eigen::Ref<const Eigen::VectorXd>& g);

  QpSettings settings_;
  Index capacity_n_;
  Index capacity_eq_;
  Index capacity_in_;

  // Sizes of the problem being solved.
  Index n_ = 0;
  Index m_eq_ = 0;
  Index m_in_ = 0;

  // Factorisation: H = L L^T, J = L^-T Q and L^-1 N = Q [R; 0] for the active normals N.
  Eigen::MatrixXd L_;
  Eigen::MatrixXd J_;
  Eigen::MatrixXd R_;
  Index q_ = 0;                 // number of active constraints
  Eigen::VectorXi active_;      // constraint ids: equality i -> i, inequality i -> m_eq + i
  Eigen::VectorXd u_;           // multipliers of the active constraints
  Eigen::Matrix<bool, Eigen::Dynamic, 1> in_active_;  // per inequality
  Eigen::Matrix<bool, Eigen::Dynamic, 1> eq_skipped_; // redundant equalities

  // Iteration vectors.
  Eigen::VectorXd x_;
  Eigen::VectorXd np_;    // normal of the constraint being added
  Eigen::VectorXd d_;     // J^T np
  double d2_norm_sq_ = 0.0;  // |d2|^2 = z^T np, d2 the part of d past the q active columns
  Eigen::VectorXd z_;     // primal step direction
  Eigen::VectorXd r_;     // dual step direction (size q)
  Eigen::VectorXd work_;  // scratch, size n
  Eigen::VectorXd slack_; // A_in x - b_in
  Eigen::VectorXd row_norm_in_;
  Eigen::VectorXi guess_; // copy of the warm-start guess (it may alias active_out_)

  // Results.
  QpStatus status_ = QpStatus::kOk;
  Eigen::VectorXd y_eq_;
  Eigen::VectorXd lambda_in_;
  Eigen::VectorXi active_out_;
  Index num_active_out_ = 0;
  double objective_ = 0.0;
  int iterations_ = 0;
};

}  // namespace surefoot::wbc
