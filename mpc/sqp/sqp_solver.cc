#include "mpc/sqp/sqp_solver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::mpc {
namespace {

int NumStages(const config::MpcConfig& mpc) {
  std::ostringstream msg;
  if (!std::isfinite(mpc.horizon_s) || !(mpc.horizon_s > 0.0)) {
    msg << "MpcConfig.horizon_s = " << mpc.horizon_s << " is out of range (allowed: > 0, finite)";
  } else if (!std::isfinite(mpc.dt_s) || !(mpc.dt_s > 0.0) || mpc.dt_s > mpc.horizon_s) {
    msg << "MpcConfig.dt_s = " << mpc.dt_s << " is out of range (allowed: (0, horizon_s = "
        << mpc.horizon_s << "])";
  } else if (mpc.horizon_s / mpc.dt_s > 1000.0) {
    msg << "MpcConfig.dt_s = " << mpc.dt_s << " gives more than 1000 stages over horizon_s = "
        << mpc.horizon_s;
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  // Relative slack so that 1.0 / 0.015 = 66.67 gives 67 and 1.0 / 0.25 gives exactly 4.
  return static_cast<int>(std::ceil(mpc.horizon_s / mpc.dt_s - 1e-9));
}

bool AllFinite(const StateVector& v) { return v.allFinite(); }

int CheckThreads(int threads) {
  if (threads < 1 || threads > WorkerPool::kMaxThreads) {
    std::ostringstream msg;
    msg << "SqpSettings.threads = " << threads << " is out of range (allowed: 1.."
        << WorkerPool::kMaxThreads << ")";
    throw std::invalid_argument(msg.str());
  }
  return threads;
}

}  // namespace

SqpSettings MakeSqpSettings(const config::MpcConfig& mpc) {
  NumStages(mpc);
  if (mpc.sqp_iterations < 1) {
    std::ostringstream msg;
    msg << "MpcConfig.sqp_iterations = " << mpc.sqp_iterations << " is out of range (allowed: >= 1)";
    throw std::invalid_argument(msg.str());
  }
  SqpSettings s;
  s.iterations = mpc.sqp_iterations;
  s.threads = CheckThreads(mpc.sqp_threads);
  return s;
}

std::string_view ToString(SqpStatus status) {
  switch (status) {
    case SqpStatus::kConverged: return "converged";
    case SqpStatus::kIterationLimit: return "iteration limit";
    case SqpStatus::kStalled: return "stalled";
    case SqpStatus::kDiverged: return "diverged";
    case SqpStatus::kNaN: return "NaN";
    case SqpStatus::kQpFailed: return "QP failed";
  }
  return "unknown";
}

SqpSolver::SqpSolver(const OptimalControlProblem& problem, const config::MpcConfig& mpc,
                     const SqpSettings& settings)
    : problem_(problem),
      settings_(settings),
      num_stages_(NumStages(mpc)),
      h_(mpc.horizon_s / num_stages_),
      times_(static_cast<std::size_t>(num_stages_ + 1), 0.0),
      params_(static_cast<std::size_t>(num_stages_ + 1)),
      x_(static_cast<std::size_t>(num_stages_ + 1), StateVector::Zero()),
      x_trial_(x_),
      dx_(x_),
      u_(static_cast<std::size_t>(num_stages_ + 1), InputVector::Zero()),
      u_trial_(u_),
      du_(u_),
      stages_(static_cast<std::size_t>(num_stages_)),
      lq_(num_stages_, settings.lq_solver == LqSolverKind::kStructured),
      pool_(CheckThreads(settings.threads)),
      scratch_(static_cast<std::size_t>(settings.threads)),
      stage_cost_(static_cast<std::size_t>(num_stages_ + 1), 0.0),
      stage_defect_sq_(stage_cost_),
      stage_equality_sq_(stage_cost_),
      policy_(num_stages_ + 1) {
  if (settings.iterations < 1) {
    std::ostringstream msg;
    msg << "SqpSettings.iterations = " << settings.iterations << " is out of range (allowed: >= 1)";
    throw std::invalid_argument(msg.str());
  }
}

void SqpSolver::Initialize(double t0, const StateVector& x0) {
  const int n = num_stages_;
  pool_.Run(n + 1, [this, t0, &x0](int k, int) {
    const auto s = static_cast<std::size_t>(k);
    times_[s] = t0 + k * h_;
    problem_.plan.Sample(problem_.model, times_[s], &params_[s]);
    if (has_solution_) {
      // Warm start: the previous solution shifted to the new times (held past its end).
      x_[s] = policy_.CalcState(times_[s]);
      u_[s] = policy_.CalcInput(times_[s]);
    } else {
      x_[s] = x0;
      u_[s] = params_[s].u_ref;
    }
  });
  x_[0] = x0;
  u_[static_cast<std::size_t>(n)].setZero();
}

void SqpSolver::LinearizeStage(int k, Scratch* scratch) {
  const auto s = static_cast<std::size_t>(k);
  NodeKinematics& kin = scratch->kin;
  CostApproximation& cost = scratch->cost;
  if (k == num_stages_) {
    const InputVector zero_u = InputVector::Zero();
    problem_.model.CalcKinematics(x_[s], zero_u, true, &kin);
    const NodeContext final_node{params_[s], x_[s], zero_u, kin};
    cost.SetZero();
    AddFinalCostApproximation(problem_, final_node, &cost);
    stage_cost_[s] = cost.value;
    terminal_.Q = cost.dfdxx;
    terminal_.q = cost.dfdx;
    return;
  }
  const StateVector& x = x_[s];
  const InputVector& u = u_[s];
  LqStage<kStateDim, kInputDim>& st = stages_[s];
  problem_.model.CalcKinematics(x, u, true, &kin);
  const NodeContext node{params_[s], x, u, kin};
  // Dynamics: x+ = x + h f(x, u); the defect is b.
  const StateVector f = problem_.model.CalcFlowMap(u, kin);
  problem_.model.CalcFlowMapDerivatives(x, u, kin, &st.A, &st.B);
  st.A *= h_;
  st.A.diagonal().array() += 1.0;
  st.B *= h_;
  st.b = x + h_ * f - x_[s + 1];
  stage_defect_sq_[s] = st.b.squaredNorm();
  // Cost, integrated over the stage.
  cost.SetZero();
  AddRunningCostApproximation(problem_, node, h_, &scratch->ws, &cost);
  stage_cost_[s] = cost.value;
  st.Q = cost.dfdxx;
  st.S = cost.dfdux;
  st.R = cost.dfduu;
  st.q = cost.dfdx;
  st.r = cost.dfdu;
  // Equalities C dx + D du + e = 0.
  ConstraintValues& eq = scratch->eq;
  CalcEqualityConstraints(problem_, node, true, &scratch->ws, &eq);
  st.nc = eq.rows;
  st.C.topRows(eq.rows) = eq.dhdx.topRows(eq.rows);
  st.D.topRows(eq.rows) = eq.dhdu.topRows(eq.rows);
  st.e.head(eq.rows) = eq.value.head(eq.rows);
  stage_equality_sq_[s] = eq.value.head(eq.rows).squaredNorm();
}

void SqpSolver::EvaluateStage(int k, const std::vector<StateVector>& x,
                              const std::vector<InputVector>& u, Scratch* scratch) {
  const auto s = static_cast<std::size_t>(k);
  NodeKinematics& kin = scratch->kin;
  if (k == num_stages_) {
    const InputVector zero_u = InputVector::Zero();
    problem_.model.CalcKinematics(x[s], zero_u, false, &kin);
    const NodeContext final_node{params_[s], x[s], zero_u, kin};
    stage_cost_[s] = CalcFinalCost(problem_, final_node);
    return;
  }
  problem_.model.CalcKinematics(x[s], u[s], false, &kin);
  const NodeContext node{params_[s], x[s], u[s], kin};
  const StateVector f = problem_.model.CalcFlowMap(u[s], kin);
  stage_defect_sq_[s] = (x[s] + h_ * f - x[s + 1]).squaredNorm();
  stage_cost_[s] = h_ * CalcRunningCost(problem_, node, &scratch->ws);
  ConstraintValues& eq = scratch->eq;
  CalcEqualityConstraints(problem_, node, false, &scratch->ws, &eq);
  stage_equality_sq_[s] = eq.value.head(eq.rows).squaredNorm();
}

SqpSolver::Performance SqpSolver::SumStages() const {
  // In stage order whatever the thread count, so that the result does not depend on it.
  Performance perf;
  double violation_sq = 0.0;
  for (int k = 0; k < num_stages_; ++k) {
    const auto s = static_cast<std::size_t>(k);
    violation_sq += stage_defect_sq_[s];
    perf.cost += stage_cost_[s];
    violation_sq += stage_equality_sq_[s];
  }
  perf.cost += stage_cost_[static_cast<std::size_t>(num_stages_)];
  perf.violation = std::sqrt(violation_sq);
  return perf;
}

SqpSolver::Performance SqpSolver::Linearize() {
  pool_.Run(num_stages_ + 1, [this](int k, int thread) {
    LinearizeStage(k, &scratch_[static_cast<std::size_t>(thread)]);
  });
  return SumStages();
}

SqpSolver::Performance SqpSolver::Evaluate(const std::vector<StateVector>& x,
                                           const std::vector<InputVector>& u) {
  pool_.Run(num_stages_ + 1, [this, &x, &u](int k, int thread) {
    EvaluateStage(k, x, u, &scratch_[static_cast<std::size_t>(thread)]);
  });
  return SumStages();
}

bool SqpSolver::AcceptStep(const Performance& baseline, const Performance& trial,
                           double armijo) const {
  if (!std::isfinite(trial.cost) || !std::isfinite(trial.violation)) return false;
  if (trial.violation > settings_.g_max) return false;
  if (trial.violation < settings_.g_min && baseline.violation < settings_.g_min && armijo < 0.0) {
    return trial.cost < baseline.cost + settings_.armijo_factor * armijo;
  }
  // Filter (Waechter & Biegler): progress in the cost or in the constraint violation.
  return trial.cost < baseline.cost - settings_.gamma_c * baseline.violation ||
         trial.violation < (1.0 - settings_.gamma_c) * baseline.violation;
}

SqpStatus SqpSolver::Solve(double t0, const StateVector& x0) {
  return Solve(t0, x0, settings_.iterations);
}

SqpStatus SqpSolver::Solve(double t0, const StateVector& x0, int iterations) {
  iterations = std::max(iterations, 1);
  const int n = num_stages_;
  const auto sn = static_cast<std::size_t>(n);
  Initialize(t0, x0);
  info_ = SqpInfo{};
  SqpStatus status = SqpStatus::kIterationLimit;
  Performance perf = Linearize();
  for (int it = 0; it < iterations; ++it) {
    if (it > 0) perf = Linearize();
    if (!std::isfinite(perf.cost) || !std::isfinite(perf.violation)) {
      status = SqpStatus::kNaN;
      break;
    }
    const StateVector dx0 = StateVector::Zero();  // x_0 is set to x0 by Initialize
    const LqStatus lq = lq_.Solve(stages_.data(), terminal_, dx0, dx_.data(), du_.data());
    if (lq != LqStatus::kOk) {
      status = SqpStatus::kQpFailed;
      break;
    }
    // Directional derivative of the cost along the step (for the Armijo condition).
    double armijo = terminal_.q.dot(dx_[sn]);
    double dx_max = dx_[sn].lpNorm<Eigen::Infinity>();
    double du_max = 0.0;
    bool finite = AllFinite(dx_[sn]);
    for (int k = 0; k < n; ++k) {
      const auto s = static_cast<std::size_t>(k);
      armijo += stages_[s].q.dot(dx_[s]) + stages_[s].r.dot(du_[s]);
      dx_max = std::max(dx_max, dx_[s].lpNorm<Eigen::Infinity>());
      du_max = std::max(du_max, du_[s].lpNorm<Eigen::Infinity>());
      finite = finite && AllFinite(dx_[s]) && du_[s].allFinite();
    }
    if (!finite) {
      status = SqpStatus::kNaN;
      break;
    }
    // Line search.
    double alpha = 1.0;
    bool accepted = false;
    Performance trial;
    while (alpha >= settings_.alpha_min) {
      for (int k = 0; k <= n; ++k) {
        const auto s = static_cast<std::size_t>(k);
        x_trial_[s] = x_[s] + alpha * dx_[s];
        u_trial_[s] = k < n ? InputVector(u_[s] + alpha * du_[s]) : InputVector::Zero();
      }
      trial = Evaluate(x_trial_, u_trial_);
      if (AcceptStep(perf, trial, alpha * armijo)) {
        accepted = true;
        break;
      }
      alpha *= settings_.alpha_decay;
    }
    info_.iterations = it + 1;
    if (!accepted) {
      status = perf.violation > settings_.g_max ? SqpStatus::kDiverged : SqpStatus::kStalled;
      info_.last_step_size = 0.0;
      break;
    }
    x_.swap(x_trial_);
    u_.swap(u_trial_);
    info_.last_step_size = alpha;
    const double cost_change = std::abs(trial.cost - perf.cost);
    perf = trial;
    if (perf.violation > settings_.g_max) {
      status = SqpStatus::kDiverged;
      break;
    }
    const bool converged =
        (cost_change < settings_.cost_tolerance * std::max(1.0, std::abs(perf.cost)) &&
         perf.violation < settings_.g_min) ||
        (alpha * dx_max < settings_.step_tolerance && alpha * du_max < settings_.step_tolerance);
    if (converged) {
      status = SqpStatus::kConverged;
      if (settings_.stop_at_convergence) break;
    } else {
      status = SqpStatus::kIterationLimit;
    }
  }
  info_.status = status;
  info_.cost = perf.cost;
  info_.constraint_violation = perf.violation;
  if (!IsUsable(status)) return status;
  for (int k = 0; k <= n; ++k) {
    const auto s = static_cast<std::size_t>(k);
    policy_.times()[s] = times_[s];
    policy_.states()[s] = x_[s];
    policy_.inputs()[s] = k < n ? u_[s] : u_[s - 1];
  }
  has_solution_ = true;
  return status;
}

}  // namespace surefoot::mpc
