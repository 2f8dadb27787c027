#pragma once
/// @file
/// Multiple-shooting SQP for the OptimalControlProblem (OCS2's SqpSolver, reduced to what Surefoot
/// needs): N = ceil(horizon / dt) intervals of equal length h = horizon / N (67 of 14.9 ms for the
/// paper's 1.0 s / 0.015 s), explicit Euler discretisation x_{k+1} = x_k + h f(x_k, u_k),
/// Gauss-Newton cost Hessians, relaxed barriers for the inequalities, the equalities eliminated
/// by projection inside a Riccati recursion (mpc/sqp/riccati.h), and a filter line search on
/// (cost, constraint violation). Each Solve warm-starts from the previous solution shifted to
/// the new initial time and runs a fixed number of iterations (the real-time iteration mode), or
/// stops earlier at convergence when asked.
///
/// Real-time: after construction Solve allocates nothing, locks nothing and throws nothing
/// (tests/mpc/sqp_solver_test.cc counts allocations).

#include <string_view>
#include <vector>

#include "config/controller_config.h"
#include "mpc/ocp/problem.h"
#include "mpc/sqp/centroidal_lq_solver.h"
#include "mpc/sqp/policy.h"
#include "mpc/sqp/riccati.h"
#include "mpc/sqp/worker_pool.h"

namespace surefoot::mpc {

/// Which solver the LQ subproblem goes to: the same solution either way (up to round-off).
enum class LqSolverKind {
  kStructured,  ///< CentroidalLqSolver: exploits the centroidal model's structure (default)
  kGeneric,     ///< RiccatiSolver: dense, any structure (kept for comparisons and benchmarks)
};

struct SqpSettings {
  int iterations = 1;             ///< SQP iterations per Solve (MpcConfig::sqp_iterations)
  bool stop_at_convergence = false;  ///< stop before `iterations` once converged
  double alpha_decay = 0.5;       ///< line-search step shrink factor
  double alpha_min = 1e-3;        ///< smallest step tried
  double gamma_c = 1e-6;          ///< filter margin on the cost and the violation
  double g_max = 1e3;             ///< violation above which a step is refused / the solve diverged
  double g_min = 1e-6;            ///< violation under which the cost alone decides (Armijo)
  double armijo_factor = 1e-4;
  double cost_tolerance = 1e-6;   ///< convergence: cost change below this, violation < g_min
  double step_tolerance = 1e-6;   ///< convergence: |dx| and |du| (max norms) below this
  LqSolverKind lq_solver = LqSolverKind::kStructured;
  /// Threads that linearise and evaluate the stages (MpcConfig::sqp_threads), the calling thread
  /// included: 1..WorkerPool::kMaxThreads. The result does not depend on it.
  int threads = 1;
};

/// Settings with the iteration count of `mpc`. Throws std::invalid_argument naming the field and
/// the value when sqp_iterations < 1, horizon_s or dt_s is not > 0, or dt_s > horizon_s.
SqpSettings MakeSqpSettings(const config::MpcConfig& mpc);

enum class SqpStatus {
  kConverged,       ///< usable: converged within the iterations
  kIterationLimit,  ///< usable: all iterations done (the normal outcome of real-time iterations)
  kStalled,         ///< usable: the line search accepted no step; the iterate is unchanged
  kDiverged,        ///< not usable: constraint violation above g_max
  kNaN,             ///< not usable: a non-finite value in the linearisation or the step
  kQpFailed,        ///< not usable: the LQ subproblem was rank deficient or not convex
};
std::string_view ToString(SqpStatus status);
/// Whether the policy of a solve with this status may be applied.
constexpr bool IsUsable(SqpStatus s) {
  return s == SqpStatus::kConverged || s == SqpStatus::kIterationLimit || s == SqpStatus::kStalled;
}

/// What the last Solve did. A value.
struct SqpInfo {
  SqpStatus status = SqpStatus::kIterationLimit;
  int iterations = 0;
  double cost = 0.0;                  ///< total cost of the returned iterate
  double constraint_violation = 0.0;  ///< sqrt(sum of squared defects and equality residuals)
  double last_step_size = 0.0;
};

/// An identity: holds the problem by const reference (it must outlive the solver) and all the
/// workspace, sized at construction.
class SqpSolver {
 public:
  /// Throws as MakeSqpSettings for bad horizon or dt (taken from `mpc`), std::invalid_argument
  /// for settings.iterations < 1.
  SqpSolver(const OptimalControlProblem& problem, const config::MpcConfig& mpc,
            const SqpSettings& settings);
  SqpSolver(const SqpSolver&) = delete;
  SqpSolver& operator=(const SqpSolver&) = delete;

  /// Optimises from state x0 at absolute time t0 (s) over the horizon. The policy is replaced
  /// only when the status is usable; otherwise the previous policy stays.
  SqpStatus Solve(double t0, const StateVector& x0);
  /// The same with `iterations` (>= 1; smaller values count as 1) instead of the settings' count.
  SqpStatus Solve(double t0, const StateVector& x0, int iterations);

  const Policy& policy() const { return policy_; }
  const SqpInfo& info() const { return info_; }
  int num_stages() const { return num_stages_; }
  double stage_duration() const { return h_; }
  /// The LQ solver (whether its last solve used the structured recursion, for tests).
  const CentroidalLqSolver& lq_solver() const { return lq_; }
  /// Forget the warm start (the next Solve starts from x0 and the reference inputs).
  void Reset() { has_solution_ = false; }

 private:
  struct Performance {
    double cost = 0.0;
    double violation = 0.0;
  };
  void Initialize(double t0, const StateVector& x0);
  // One thread's scratch for the per-stage work.
  struct Scratch {
    NodeKinematics kin;
    NodeWorkspace ws;
    CostApproximation cost;
    ConstraintValues eq;
  };
  Performance Linearize();
  Performance Evaluate(const std::vector<StateVector>& x, const std::vector<InputVector>& u);
  // Stage k's (k = num_stages: the terminal node's) share of Linearize / Evaluate.
  void LinearizeStage(int k, Scratch* scratch);
  void EvaluateStage(int k, const std::vector<StateVector>& x, const std::vector<InputVector>& u,
                     Scratch* scratch);
  Performance SumStages() const;
  bool AcceptStep(const Performance& baseline, const Performance& trial, double armijo) const;

  const OptimalControlProblem& problem_;
  SqpSettings settings_;
  int num_stages_ = 0;
  double h_ = 0.0;
  bool has_solution_ = false;

  std::vector<double> times_;
  std::vector<NodeParams> params_;
  std::vector<StateVector> x_, x_trial_, dx_;
  std::vector<InputVector> u_, u_trial_, du_;
  std::vector<LqStage<kStateDim, kInputDim>> stages_;
  LqTerminal<kStateDim> terminal_;
  CentroidalLqSolver lq_;
  WorkerPool pool_;
  std::vector<Scratch> scratch_;  // one per thread of the pool
  std::vector<double> stage_cost_, stage_defect_sq_, stage_equality_sq_;
  Policy policy_;
  SqpInfo info_;
};

}  // namespace surefoot::mpc
