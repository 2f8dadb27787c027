// One SQP iteration of the MPC on the paper's crawl problem (1.0 s horizon, dt 0.015 s: 67
// stages), as the 100 Hz loop runs it: real-time iterations along a closed-loop crawl stride on
// the model, each warm-started from the previous one, with 1 and 2 threads (SqpSettings::threads)
// and, side by side, with the generic dense LQ solver the structured one replaced. Records every
// call's wall time and its thread CPU time (the honest "one core" figure on a shared machine,
// where other processes' time lands in the wall time; with 2 threads the worker's share is only
// in the wall time) and reports their median and p99.
//   build/release/bench/bench_mpc --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// (each repetition reports the median and p99 of its own calls as counters; the aggregates are
// their median, mean and spread over the repetitions).
//
// The Ipopt part (mpc/to): the same 67-stage problem solved to convergence by Ipopt with the
// inequalities as the SQP's relaxed barriers (the same NLP), and its ratio to one SQP iteration
// (counter ratio_to_sqp_iteration: CPU medians, the SQP's measured in the same run);
// and the full-stride TO (4.0 s, target 10 cm ahead, hard inequalities) at TO time steps of
// 100, 50 and 15 ms, with Ipopt's iteration count and the NLP's size.
//   build/release/bench/bench_mpc --benchmark_filter='Ipopt|StrideTo'

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc/to/stride_optimizer.h"
#include "tests/mpc/mpc_test_util.h"

namespace surefoot::mpc {
namespace {

constexpr int kStrideSteps = 400;  // 4.0 s at 100 Hz
constexpr double kDt = 0.01;

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Element at quantile q of sorted values.
double Quantile(const std::vector<double>& sorted, double q) {
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size()));
  return sorted[std::min(sorted.size() - 1, i)];
}

// The crawl problem of the MPC: stride from FR, 10 cm ahead, from the nominal stance.
struct CrawlSqp {
  explicit CrawlSqp(int threads, LqSolverKind lq)
      : mpc(testing::TestMpcConfig()),
        problem(MakeLocomotionProblem(testing::AliengoCentroidal(), mpc)),
        x_start(testing::NominalStandingState()) {
    config::GaitConfig gait;
    CrawlRequest request;
    request.first_leg = 0;
    request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
    problem.plan = MakeCrawlPlan(testing::AliengoCentroidal(), x_start, 0.0, gait, request);
    SqpSettings settings = MakeSqpSettings(mpc);
    settings.iterations = 1;
    settings.threads = threads;
    settings.lq_solver = lq;
    solver = std::make_unique<SqpSolver>(problem, mpc, settings);
    x = x_start;
  }
  // One real-time iteration at the next 100 Hz tick, closed loop on the policy; the stride
  // starts again after 4 s.
  SqpStatus Step() {
    const double t = step * kDt;
    const SqpStatus status = solver->Solve(t, x);
    x = solver->policy().CalcState(t + kDt);
    if (++step == kStrideSteps) {
      step = 0;
      x = x_start;
      solver->Reset();
    }
    return status;
  }

  config::MpcConfig mpc;
  OptimalControlProblem problem;
  StateVector x_start;
  StateVector x;
  std::unique_ptr<SqpSolver> solver;
  int step = 0;
};

// Median of the thread CPU time of `calls` iterations along the crawl (one thread, structured LQ).
double MeasureSqpCpuMedianMs(int calls) {
  CrawlSqp crawl(1, LqSolverKind::kStructured);
  std::vector<double> cpu_ms;
  for (int i = 0; i < calls; ++i) {
    const double begin = ThreadCpuMs();
    benchmark::DoNotOptimize(crawl.Step());
    cpu_ms.push_back(ThreadCpuMs() - begin);
  }
  std::sort(cpu_ms.begin(), cpu_ms.end());
  return Quantile(cpu_ms, 0.5);
}

void RunSqpIterationCrawl(benchmark::State& state, LqSolverKind lq) {
  CrawlSqp crawl(static_cast<int>(state.range(0)), lq);
  std::vector<double> wall_ms, cpu_ms;
  wall_ms.reserve(1 << 20);
  cpu_ms.reserve(1 << 20);
  for (auto _ : state) {
    const double cpu_begin = ThreadCpuMs();
    const auto begin = std::chrono::steady_clock::now();
    const SqpStatus status = crawl.Step();
    const auto end = std::chrono::steady_clock::now();
    cpu_ms.push_back(ThreadCpuMs() - cpu_begin);
    benchmark::DoNotOptimize(status);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(end - begin).count());
  }
  std::sort(wall_ms.begin(), wall_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  state.counters["median_ms"] = Quantile(wall_ms, 0.5);
  state.counters["p99_ms"] = Quantile(wall_ms, 0.99);
  // The calling thread's CPU time only: with threads > 1 the workers' share is not in it.
  state.counters["cpu_median_ms"] = Quantile(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = Quantile(cpu_ms, 0.99);
  state.counters["stages"] = crawl.solver->num_stages();
}

// The SQP as it runs in the mpc loop (structured LQ solver), with state.range(0) threads.
void BM_SqpIterationCrawl(benchmark::State& state) {
  RunSqpIterationCrawl(state, LqSolverKind::kStructured);
}
BENCHMARK(BM_SqpIterationCrawl)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(4.0);

// The same with the generic dense Riccati recursion (RiccatiSolver) for the LQ subproblem: the
// LQ solver this one replaced, side by side.
void BM_SqpIterationCrawlGenericLq(benchmark::State& state) {
  RunSqpIterationCrawl(state, LqSolverKind::kGeneric);
}
BENCHMARK(BM_SqpIterationCrawlGenericLq)->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(4.0);

// ---- mpc/to: Ipopt ------------------------------------------------------------------------------

// Times repeated Ipopt solves of `problem` from x0 at t = 0 and reports wall and thread CPU
// median and p99, the first solve (which also finds the sparsity patterns), Ipopt's iterations
// and the NLP's size.
void RunIpoptSolves(benchmark::State& state, const OptimalControlProblem& problem,
                    const StateVector& x0, const ToSettings& settings) {
  StrideOptimizer optimizer(problem, settings);
  std::vector<double> wall_ms, cpu_ms;
  double first_ms = -1.0;
  for (auto _ : state) {
    const double cpu_begin = ThreadCpuMs();
    const auto begin = std::chrono::steady_clock::now();
    const ToStatus status = optimizer.Solve(0.0, x0);
    const auto end = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double, std::milli>(end - begin).count();
    benchmark::DoNotOptimize(status);
    if (!IsUsable(status)) {
      state.SkipWithError(optimizer.info().message.c_str());
      break;
    }
    if (first_ms < 0.0) {
      first_ms = wall;
      continue;  // the steady state (patterns known) is what the figures report
    }
    cpu_ms.push_back(ThreadCpuMs() - cpu_begin);
    wall_ms.push_back(wall);
  }
  if (wall_ms.empty()) return;
  std::sort(wall_ms.begin(), wall_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  state.counters["median_ms"] = Quantile(wall_ms, 0.5);
  state.counters["p99_ms"] = Quantile(wall_ms, 0.99);
  state.counters["cpu_median_ms"] = Quantile(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = Quantile(cpu_ms, 0.99);
  state.counters["first_ms"] = first_ms;
  state.counters["iterations"] = optimizer.info().iterations;
  state.counters["intervals"] = optimizer.num_intervals();
  state.counters["variables"] = optimizer.info().num_variables;
  state.counters["constraints"] = optimizer.info().num_constraints;
}

// The paper's stride: crawl from FR, 4.0 s, base target 10 cm ahead.
Plan MakeStridePlan(const StateVector& x_start) {
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 0;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  return MakeCrawlPlan(testing::AliengoCentroidal(), x_start, 0.0, gait, request);
}

// The MPC's 1.0 s / 0.015 s problem (67 stages) solved to convergence by Ipopt, barriers soft.
void BM_IpoptMpcProblem(benchmark::State& state) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  const StateVector x_start = testing::NominalStandingState();
  problem.plan = MakeStridePlan(x_start);
  ToSettings settings;
  settings.horizon_s = mpc.horizon_s;
  settings.dt_s = mpc.dt_s;
  settings.inequalities.hard = false;
  RunIpoptSolves(state, problem, x_start, settings);
  // The ratio to one SQP iteration on the same machine, measured here so that it is of one run.
  if (state.counters.count("cpu_median_ms") != 0) {
    const double sqp_ms = MeasureSqpCpuMedianMs(800);
    state.counters["sqp_cpu_median_ms"] = sqp_ms;
    state.counters["ratio_to_sqp_iteration"] = state.counters["cpu_median_ms"] / sqp_ms;
  }
}
BENCHMARK(BM_IpoptMpcProblem)->Unit(benchmark::kMillisecond)->MinTime(4.0);

// The full-stride TO with time step dt_s; gradient_only_costs false: the exact Hessian's gradient
// differences take each cost's full quadratic approximation, as before CostTerm::AddGradient
// (the same solution to the bit: tests/mpc/to_stride_test.cc).
void RunStrideTo(benchmark::State& state, double dt_s, bool gradient_only_costs) {
  OptimalControlProblem problem =
      MakeLocomotionProblem(testing::AliengoCentroidal(), testing::TestMpcConfig());
  const StateVector x_start = testing::NominalStandingState();
  problem.plan = MakeStridePlan(x_start);
  ToSettings settings;
  settings.dt_s = dt_s;
  settings.gradient_only_costs = gradient_only_costs;
  RunIpoptSolves(state, problem, x_start, settings);
}

// The TO time step state.range(0) in ms.
void BM_StrideTo(benchmark::State& state) {
  RunStrideTo(state, 1e-3 * static_cast<double>(state.range(0)), true);
}
BENCHMARK(BM_StrideTo)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->MinTime(4.0);
BENCHMARK(BM_StrideTo)->Arg(15)->Unit(benchmark::kMillisecond)->Iterations(4);

void BM_StrideToFullCostApproximations(benchmark::State& state) { RunStrideTo(state, 0.1, false); }
BENCHMARK(BM_StrideToFullCostApproximations)->Unit(benchmark::kMillisecond)->MinTime(4.0);

}  // namespace
}  // namespace surefoot::mpc

BENCHMARK_MAIN();
