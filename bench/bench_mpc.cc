// One SQP iteration of the MPC on the paper's crawl problem (1.0 s horizon, dt 0.015 s: 67
// stages), as the 100 Hz loop runs it: real-time iterations along a closed-loop crawl stride on
// the model, each warm-started from the previous one. Records every call's wall time and its
// thread CPU time (the honest "one core" figure on a shared machine, where other processes'
// time lands in the wall time) and reports their median and p99 (target p99 <= 5 ms).
//   build/release/bench/bench_mpc --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <time.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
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

void BM_SqpIterationCrawl(benchmark::State& state) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  const StateVector x_start = testing::NominalStandingState();
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 0;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  problem.plan = MakeCrawlPlan(testing::AliengoCentroidal(), x_start, 0.0, gait, request);
  SqpSettings settings = MakeSqpSettings(mpc);
  settings.iterations = 1;
  SqpSolver solver(problem, mpc, settings);
  std::vector<double> wall_ms, cpu_ms;
  wall_ms.reserve(1 << 20);
  cpu_ms.reserve(1 << 20);
  StateVector x = x_start;
  int step = 0;
  for (auto _ : state) {
    const double t = step * kDt;
    const double cpu_begin = ThreadCpuMs();
    const auto begin = std::chrono::steady_clock::now();
    const SqpStatus status = solver.Solve(t, x);
    const auto end = std::chrono::steady_clock::now();
    cpu_ms.push_back(ThreadCpuMs() - cpu_begin);
    benchmark::DoNotOptimize(status);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(end - begin).count());
    x = solver.policy().CalcState(t + kDt);
    if (++step == kStrideSteps) {  // start the stride again
      step = 0;
      x = x_start;
      solver.Reset();
    }
  }
  std::sort(wall_ms.begin(), wall_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  state.counters["median_ms"] = Quantile(wall_ms, 0.5);
  state.counters["p99_ms"] = Quantile(wall_ms, 0.99);
  state.counters["cpu_median_ms"] = Quantile(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = Quantile(cpu_ms, 0.99);
  state.counters["stages"] = solver.num_stages();
}
BENCHMARK(BM_SqpIterationCrawl)->Unit(benchmark::kMillisecond)->MinTime(4.0);

}  // namespace
}  // namespace surefoot::mpc

BENCHMARK_MAIN();
