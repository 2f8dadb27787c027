#pragma once
/// @file
/// The stride trajectory optimisation (paper Sec. II-B): the OptimalControlProblem over a whole
/// stride (the probing leg's swing and the three that follow), transcribed by direct multiple
/// shooting (mpc/to/transcription.h) and solved by Ipopt (3.11, MUMPS) with the inequalities as
/// hard constraints (friction cone, foot placement, contact force and joint limits; the two
/// probing constraints stay soft, as the paper has them).
///
/// Hessian: by default the exact Hessian of the Lagrangian, by forward differences of the
/// analytic first derivatives node by node (the problem provides first derivatives only), about
/// 24 gradient evaluations per node thanks to a column grouping. The curvature of the dynamics
/// (d x f, w x d) and of the foot velocities (J(q) qd) matters here: on the flat 4.0 s stride the
/// exact Hessian converges in 4 iterations, while the cost's Gauss-Newton Hessian alone (what the
/// SQP uses) and Ipopt's L-BFGS both stop at 300 iterations without converging.
///
/// Time step: 0.1 s by default. The flat stride then solves in about 55 ms of CPU (40 intervals,
/// 1944 variables); at 0.05 s it takes about 80 ms and at the MPC's 0.015 s about 500 ms
/// (bench/bench_mpc.cc, BM_StrideTo, medians on the 2-core development machine). Feet land on the ground at these steps (within 1 mm at
/// 0.1 s and 0.05 s) thanks to the position feedback of the foot velocity constraints
/// (kFootPositionErrorGain in mpc/ocp/problem.h); following the normal velocity reference alone,
/// explicit Euler landed them 3 cm above it at 0.1 s.
///
/// Touch-down positions: the foot positions at the first stance node after each swing, p_WF(x_k)
/// by the leg kinematics of the joint positions in the state. They are free in the tangential
/// directions (the swing feet follow the reference only along the surface normal) and held by
/// the foot placement half-spaces A p + b >= 0 at every stance node after the touch-down; explicit
/// foothold variables would only add the equality p = p_WF(x_k).
///
/// Not real-time: Solve allocates (Ipopt does) and takes tens of milliseconds; run it on a
/// worker. Ipopt 3.11 with MUMPS is not re-entrant: one Solve at a time per process. Ipopt
/// prints nothing unless ToSettings::print_level > 0, and reads no ipopt.opt file.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mpc/ocp/problem.h"
#include "mpc/to/transcription.h"

namespace surefoot::mpc {

enum class ToHessian {
  kExact,          ///< exact, by differences of the analytic gradients (default)
  kGaussNewton,    ///< the cost's Gauss-Newton Hessian, no constraint curvature
  kLimitedMemory,  ///< Ipopt's L-BFGS
};

/// Settings of the stride TO. A value.
struct ToSettings {
  double horizon_s = 4.0;      ///< the stride (config::GaitConfig::stride_duration_s)
  double dt_s = 0.1;           ///< TO time step (see the file comment); N = ceil(horizon / dt)
                               ///< intervals of horizon / N
  ToHessian hessian = ToHessian::kExact;
  /// With the exact Hessian: each gradient difference takes only the costs' values and
  /// gradients (CostTerm::AddGradient; the same numbers to the bit). false: their full quadratic
  /// approximations, Gauss-Newton Hessians computed and dropped, as before; kept so that bench_mpc
  /// and the tests can compare the two in one run.
  bool gradient_only_costs = true;
  InequalityTreatment inequalities;
  int max_iterations = 100;    ///< Ipopt's max_iter (flat stride: 4; with active regions: ~20)
  double tolerance = 1e-6;     ///< Ipopt's tol (scaled KKT error)
  double max_cpu_time_s = 10.0;
  int print_level = 0;         ///< Ipopt's print_level 0..12; 0 prints nothing at all
};

/// Why a solve ended: Ipopt's ApplicationReturnStatus (its exception, memory and internal error
/// codes all become kInternalError).
enum class ToStatus {
  kSolved,                   ///< usable: converged to the tolerance
  kSolvedToAcceptableLevel,  ///< usable: converged to Ipopt's acceptable tolerance
  kInfeasible,               ///< Ipopt detected a locally infeasible problem
  kSearchDirectionTooSmall,
  kDiverging,
  kUserStop,
  kFeasiblePointFound,
  kIterationLimit,
  kRestorationFailed,
  kStepComputationFailed,
  kTimeLimit,
  kTooFewDegreesOfFreedom,
  kInvalidProblem,
  kInvalidOption,
  kInvalidNumber,            ///< a NaN or infinity in an evaluation
  kInternalError,            ///< an exception, out of memory or an Ipopt internal error
};
/// A short description ("solved", "infeasible problem detected", ...).
std::string_view ToString(ToStatus status);
/// Whether the trajectory of a solve with this status may be used.
constexpr bool IsUsable(ToStatus s) {
  return s == ToStatus::kSolved || s == ToStatus::kSolvedToAcceptableLevel;
}

/// The optimised trajectory on the node times: N + 1 states, N inputs (u_k holds on
/// [t_k, t_{k+1})). A value.
struct StrideTrajectory {
  std::vector<double> times;
  std::vector<StateVector> states;
  std::vector<InputVector> inputs;
  int num_intervals() const { return static_cast<int>(inputs.size()); }
};

/// What the last solve did. A value.
struct ToInfo {
  ToStatus status = ToStatus::kInternalError;
  int ipopt_status = 0;          ///< Ipopt's ApplicationReturnStatus code
  int iterations = 0;
  double cost = 0.0;             ///< objective at the returned point
  double constraint_violation = 0.0;  ///< max norm, unscaled
  double dual_infeasibility = 0.0;    ///< max norm of the Lagrangian's gradient, unscaled
  double complementarity = 0.0;
  int num_variables = 0;
  int num_constraints = 0;
  std::string message;           ///< status, code, iterations and residuals in one line
};

/// An identity: holds the problem by const reference (it must outlive the optimizer; change its
/// plan and terms only between solves) and one Ipopt application.
class StrideOptimizer {
 public:
  /// Throws std::invalid_argument naming the field when horizon_s or dt_s is not > 0 and finite,
  /// dt_s > horizon_s or gives more than 1000 intervals, max_iterations < 1, tolerance or
  /// max_cpu_time_s is not > 0, or print_level is outside 0..12.
  StrideOptimizer(const OptimalControlProblem& problem, const ToSettings& settings);
  ~StrideOptimizer();
  StrideOptimizer(const StrideOptimizer&) = delete;
  StrideOptimizer& operator=(const StrideOptimizer&) = delete;

  /// Optimises from state x0 at absolute time t0 (s) over [t0, t0 + horizon_s], starting from the
  /// plan's references. Returns the status (also in info()); the trajectory is replaced only when
  /// the status is usable. Throws std::invalid_argument when x0 or t0 is not finite.
  ToStatus Solve(double t0, const StateVector& x0);

  const StrideTrajectory& trajectory() const { return trajectory_; }
  const ToInfo& info() const { return info_; }
  int num_intervals() const { return num_intervals_; }
  double interval() const { return h_; }
  /// The NLP of the last Solve (for checks and reports).
  const StrideTranscription& transcription() const { return transcription_; }

 private:
  class Impl;
  ToSettings settings_;
  int num_intervals_ = 0;
  double h_ = 0.0;
  StrideTranscription transcription_;
  StrideTrajectory trajectory_;
  ToInfo info_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace surefoot::mpc
