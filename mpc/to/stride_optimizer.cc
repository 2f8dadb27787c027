#include "mpc/to/stride_optimizer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

namespace surefoot::mpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's view of the transcription: every callback forwards to it; the solution is copied out.
class StrideTnlp final : public Ipopt::TNLP {
 public:
  explicit StrideTnlp(StrideTranscription* transcription) : tr_(*transcription) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = tr_.num_variables();
    m = tr_.num_constraints();
    nnz_jac_g = tr_.num_jacobian_nonzeros();
    nnz_h_lag = tr_.num_hessian_nonzeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    tr_.GetBounds(x_l, x_u, g_l, g_u);
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // no dual warm start is offered
    if (init_x) tr_.GetInitialGuess(x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool new_x, Number& obj_value) override {
    if (new_x) tr_.SetPoint(x);
    obj_value = tr_.CalcCost();
    return true;
  }

  bool eval_grad_f(Index, const Number* x, bool new_x, Number* grad_f) override {
    if (new_x) tr_.SetPoint(x);
    tr_.CalcCostGradient(grad_f);
    return true;
  }

  bool eval_g(Index, const Number* x, bool new_x, Index, Number* g) override {
    if (new_x) tr_.SetPoint(x);
    tr_.CalcConstraints(g);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {
      tr_.GetJacobianStructure(i_row, j_col);
      return true;
    }
    if (new_x) tr_.SetPoint(x);
    tr_.CalcConstraintJacobian(values);
    return true;
  }

  bool eval_h(Index, const Number* x, bool new_x, Number obj_factor, Index, const Number* lambda,
              bool, Index, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      tr_.GetHessianStructure(i_row, j_col);
      return true;
    }
    if (new_x) tr_.SetPoint(x);
    tr_.CalcHessian(obj_factor, lambda, values);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(x, x + n);
    objective_ = obj_value;
    has_solution_ = true;
  }

  void Reset() { has_solution_ = false; }
  bool has_solution() const { return has_solution_; }
  const std::vector<double>& solution() const { return solution_; }
  double objective() const { return objective_; }

 private:
  StrideTranscription& tr_;
  std::vector<double> solution_;
  double objective_ = 0.0;
  bool has_solution_ = false;
};

ToStatus MapStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return ToStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return ToStatus::kSolvedToAcceptableLevel;
    case Ipopt::Infeasible_Problem_Detected: return ToStatus::kInfeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small: return ToStatus::kSearchDirectionTooSmall;
    case Ipopt::Diverging_Iterates: return ToStatus::kDiverging;
    case Ipopt::User_Requested_Stop: return ToStatus::kUserStop;
    case Ipopt::Feasible_Point_Found: return ToStatus::kFeasiblePointFound;
    case Ipopt::Maximum_Iterations_Exceeded: return ToStatus::kIterationLimit;
    case Ipopt::Restoration_Failed: return ToStatus::kRestorationFailed;
    case Ipopt::Error_In_Step_Computation: return ToStatus::kStepComputationFailed;
    case Ipopt::Maximum_CpuTime_Exceeded: return ToStatus::kTimeLimit;
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return ToStatus::kTooFewDegreesOfFreedom;
    case Ipopt::Invalid_Problem_Definition: return ToStatus::kInvalidProblem;
    case Ipopt::Invalid_Option: return ToStatus::kInvalidOption;
    case Ipopt::Invalid_Number_Detected: return ToStatus::kInvalidNumber;
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error: return ToStatus::kInternalError;
  }
  return ToStatus::kInternalError;
}

[[noreturn]] void ThrowSetting(const char* field, double value, const char* allowed) {
  std::ostringstream msg;
  msg << "ToSettings." << field << " = " << value << " is out of range (allowed: " << allowed << ")";
  throw std::invalid_argument(msg.str());
}

int CountIntervals(const ToSettings& s) {
  if (!std::isfinite(s.horizon_s) || !(s.horizon_s > 0.0)) ThrowSetting("horizon_s", s.horizon_s, "> 0, finite");
  if (!std::isfinite(s.dt_s) || !(s.dt_s > 0.0) || s.dt_s > s.horizon_s) {
    ThrowSetting("dt_s", s.dt_s, "(0, horizon_s]");
  }
  if (s.horizon_s / s.dt_s > 1000.0) ThrowSetting("dt_s", s.dt_s, "at most 1000 intervals over horizon_s");
  if (s.max_iterations < 1) ThrowSetting("max_iterations", s.max_iterations, ">= 1");
  if (!std::isfinite(s.tolerance) || !(s.tolerance > 0.0)) ThrowSetting("tolerance", s.tolerance, "> 0, finite");
  if (!std::isfinite(s.max_cpu_time_s) || !(s.max_cpu_time_s > 0.0)) {
    ThrowSetting("max_cpu_time_s", s.max_cpu_time_s, "> 0, finite");
  }
  if (s.print_level < 0 || s.print_level > 12) ThrowSetting("print_level", s.print_level, "0..12");
  // Relative slack so that 4.0 / 0.1 gives exactly 40 (as the SQP counts its stages).
  return static_cast<int>(std::ceil(s.horizon_s / s.dt_s - 1e-9));
}

TranscriptionHessian ToTranscriptionHessian(ToHessian h) {
  switch (h) {
    case ToHessian::kExact: return TranscriptionHessian::kExact;
    case ToHessian::kGaussNewton: return TranscriptionHessian::kGaussNewton;
    case ToHessian::kLimitedMemory: return TranscriptionHessian::kNone;
  }
  return TranscriptionHessian::kExact;
}

}  // namespace

std::string_view ToString(ToStatus status) {
  switch (status) {
    case ToStatus::kSolved: return "solved";
    case ToStatus::kSolvedToAcceptableLevel: return "solved to acceptable level";
    case ToStatus::kInfeasible: return "infeasible problem detected";
    case ToStatus::kSearchDirectionTooSmall: return "search direction becomes too small";
    case ToStatus::kDiverging: return "diverging iterates";
    case ToStatus::kUserStop: return "user requested stop";
    case ToStatus::kFeasiblePointFound: return "feasible point found";
    case ToStatus::kIterationLimit: return "maximum iterations exceeded";
    case ToStatus::kRestorationFailed: return "restoration failed";
    case ToStatus::kStepComputationFailed: return "error in step computation";
    case ToStatus::kTimeLimit: return "maximum CPU time exceeded";
    case ToStatus::kTooFewDegreesOfFreedom: return "not enough degrees of freedom";
    case ToStatus::kInvalidProblem: return "invalid problem definition";
    case ToStatus::kInvalidOption: return "invalid option";
    case ToStatus::kInvalidNumber: return "invalid number detected";
    case ToStatus::kInternalError: return "internal error";
  }
  return "unknown";
}

class StrideOptimizer::Impl {
 public:
  Impl(StrideTranscription* transcription, const ToSettings& s)
      : app(IpoptApplicationFactory()),
        tnlp(new StrideTnlp(transcription)) {
    Ipopt::OptionsList& o = *app->Options();
    // "sb" suppresses the banner that print_level 0 alone still prints (Ipopt 3.11).
    o.SetStringValue("sb", "yes");
    o.SetIntegerValue("print_level", s.print_level);
    o.SetIntegerValue("max_iter", s.max_iterations);
    o.SetNumericValue("tol", s.tolerance);
    o.SetNumericValue("max_cpu_time", s.max_cpu_time_s);
    o.SetStringValue("hessian_approximation",
                     s.hessian == ToHessian::kLimitedMemory ? "limited-memory" : "exact");
    // The references are a good start: a small initial barrier parameter with bound multipliers
    // that match it (mu / slack) and zero constraint multipliers (no least-squares solve) take
    // about 4 iterations on the flat-ground stride where Ipopt's defaults take about 17.
    o.SetStringValue("mu_strategy", "adaptive");
    o.SetNumericValue("mu_init", 1e-4);
    o.SetStringValue("bound_mult_init_method", "mu-based");
    o.SetNumericValue("constr_mult_init_max", 0.0);
    // MUMPS's weighted matching (MC64, its permuting scaling) took about a fifth of the stride's
    // time (dmumps_mtransw in perf) without changing the iterations: off.
    o.SetIntegerValue("mumps_permuting_scaling", 0);
    // An empty file name: no ipopt.opt from the working directory can change the solver.
    status_at_init = app->Initialize("");
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<StrideTnlp> tnlp;
  Ipopt::ApplicationReturnStatus status_at_init = Ipopt::Solve_Succeeded;
};

StrideOptimizer::StrideOptimizer(const OptimalControlProblem& problem, const ToSettings& settings)
    : settings_(settings),
      num_intervals_(CountIntervals(settings)),
      h_(settings.horizon_s / num_intervals_),
      transcription_(problem, settings.inequalities, ToTranscriptionHessian(settings.hessian)),
      impl_(std::make_unique<Impl>(&transcription_, settings)) {
  transcription_.set_gradient_only_costs(settings.gradient_only_costs);
}

StrideOptimizer::~StrideOptimizer() = default;

ToStatus StrideOptimizer::Solve(double t0, const StateVector& x0) {
  if (!std::isfinite(t0) || !x0.allFinite()) {
    throw std::invalid_argument("StrideOptimizer::Solve: the initial time or state is not finite");
  }
  transcription_.Setup(t0, x0, num_intervals_, h_);
  info_ = ToInfo{};
  info_.num_variables = transcription_.num_variables();
  info_.num_constraints = transcription_.num_constraints();
  impl_->tnlp->Reset();
  Ipopt::ApplicationReturnStatus code = impl_->status_at_init;
  if (code == Ipopt::Solve_Succeeded) {
    code = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(impl_->tnlp)));
  }
  info_.status = MapStatus(code);
  info_.ipopt_status = static_cast<int>(code);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  if (Ipopt::IsValid(stats)) {
    info_.iterations = stats->IterationCount();
    double kkt_error = 0.0;
    stats->Infeasibilities(info_.dual_infeasibility, info_.constraint_violation,
                           info_.complementarity, kkt_error);
  }
  if (impl_->tnlp->has_solution()) info_.cost = impl_->tnlp->objective();
  std::ostringstream msg;
  msg << "stride TO: " << ToString(info_.status) << " (Ipopt status " << info_.ipopt_status << ") after "
      << info_.iterations << " iterations; cost " << info_.cost << ", constraint violation "
      << info_.constraint_violation << ", dual infeasibility " << info_.dual_infeasibility;
  if (!IsUsable(info_.status) && impl_->tnlp->has_solution()) {
    // Name the most violated constraint of the last iterate: what the state machine should log.
    const std::vector<double>& z = impl_->tnlp->solution();
    const int m = transcription_.num_constraints();
    std::vector<double> g(static_cast<std::size_t>(m)), g_lower(g.size()), g_upper(g.size());
    std::vector<double> z_lower(z.size()), z_upper(z.size());
    transcription_.GetBounds(z_lower.data(), z_upper.data(), g_lower.data(), g_upper.data());
    transcription_.SetPoint(z.data());
    transcription_.CalcConstraints(g.data());
    int worst = -1;
    double worst_violation = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double v = std::max(g_lower[i] - g[i], g[i] - g_upper[i]);
      if (v > worst_violation) {
        worst_violation = v;
        worst = static_cast<int>(i);
      }
    }
    if (worst >= 0) {
      msg << "; largest violation " << worst_violation << " at " << transcription_.DescribeConstraint(worst);
    }
  }
  info_.message = msg.str();
  if (!IsUsable(info_.status) || !impl_->tnlp->has_solution()) return info_.status;

  const std::vector<double>& z = impl_->tnlp->solution();
  const auto nodes = static_cast<std::size_t>(num_intervals_ + 1);
  trajectory_.times.resize(nodes);
  trajectory_.states.resize(nodes);
  trajectory_.inputs.resize(nodes - 1);
  for (int k = 0; k <= num_intervals_; ++k) {
    const auto s = static_cast<std::size_t>(k);
    trajectory_.times[s] = transcription_.time(k);
    trajectory_.states[s] = StrideTranscription::StateOf(z.data(), k);
    if (k < num_intervals_) trajectory_.inputs[s] = StrideTranscription::InputOf(z.data(), k);
  }
  return info_.status;
}

}  // namespace surefoot::mpc

