// DenseQpSolver on the WBC's force-distribution QP: 12 forces (4 stance legs), 24 inequalities
// (4-sided friction pyramid about a tilted normal, normal force in [5, 400] N), either with the CoM
// wrench in the cost ("soft", 0 equalities) or as 6 equalities. Each benchmark times every Solve
// itself and reports the median and the 99th percentile (counters median_us, p99_us) besides Google
// Benchmark's mean, over a pool of seeded random problems so that the active sets vary.
//
//   build/release/bench/bench_qp

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "tests/wbc/qp_test_problems.h"  // the tests' seeded problem generators
#include "wbc/qp/dense_qp_solver.h"

namespace surefoot::wbc {
namespace {

using testing::MakeForceDistributionQp;
using testing::QpProblem;
using Clock = std::chrono::steady_clock;

constexpr int kPoolSize = 512;

std::vector<QpProblem> MakePool(int legs, bool wrench_equality) {
  std::mt19937 rng(2025);
  std::vector<QpProblem> pool;
  pool.reserve(kPoolSize);
  for (int i = 0; i < kPoolSize; ++i) {
    pool.push_back(MakeForceDistributionQp(legs, wrench_equality, rng));
  }
  return pool;
}

// Median and 99th percentile of the recorded solve times, as counters in microseconds.
void ReportPercentiles(benchmark::State& state, std::vector<double>& seconds, double iterations) {
  if (seconds.empty()) return;
  const auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(seconds.size() - 1));
    const auto kth = seconds.begin() + static_cast<std::ptrdiff_t>(k);
    std::nth_element(seconds.begin(), kth, seconds.end());
    return seconds[k] * 1e6;
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = *std::max_element(seconds.begin(), seconds.end()) * 1e6;
  state.counters["iterations"] = iterations / static_cast<double>(seconds.size());
}

void RunPool(benchmark::State& state, int legs, bool wrench_equality) {
  const std::vector<QpProblem> pool = MakePool(legs, wrench_equality);
  DenseQpSolver solver(12, 6, 24);
  std::vector<double> seconds;
  seconds.reserve(1 << 20);
  double qp_iterations = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    const QpProblem& p = pool[k++ % pool.size()];
    const auto start = Clock::now();
    const QpStatus status = solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
    const auto stop = Clock::now();
    benchmark::DoNotOptimize(status);
    if (status != QpStatus::kOk) state.SkipWithError("a pool problem was not solved");
    if (seconds.size() < seconds.capacity()) {
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
    }
    qp_iterations += solver.iterations();
  }
  ReportPercentiles(state, seconds, qp_iterations);
}

void BM_ForceDistributionSoft(benchmark::State& state) { RunPool(state, 4, false); }
void BM_ForceDistributionWrenchEquality(benchmark::State& state) { RunPool(state, 4, true); }
void BM_ForceDistributionSoftThreeLegs(benchmark::State& state) { RunPool(state, 3, false); }

// Successive control cycles at 250 Hz: fixed feet, a desired wrench that swings at 0.5 Hz along a
// random direction, solved cold or warm-started from the previous cycle's active set.
void RunCycles(benchmark::State& state, bool warm) {
  std::mt19937 rng(7);
  const QpProblem base = MakeForceDistributionQp(4, false, rng);
  // g = -G^T w - bias f_ref is affine in w: a wrench change G v moves g by -G^T G v.
  QpProblem p = base;
  const Eigen::MatrixXd GtG = base.H - 1e-3 * Eigen::MatrixXd::Identity(12, 12);
  const Eigen::VectorXd direction = GtG * testing::RandomNormal(12, 1, rng).normalized() * 60.0;
  DenseQpSolver solver(12, 0, 24);
  std::vector<double> seconds;
  seconds.reserve(1 << 20);
  double qp_iterations = 0.0;
  long cycle = 0;
  for (auto _ : state) {
    const double phase = 2.0 * std::numbers::pi * 0.5 * static_cast<double>(cycle++) / 250.0;
    p.g = base.g + std::sin(phase) * direction;
    const auto start = Clock::now();
    const QpStatus status =
        warm ? solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in, solver.active_set())
             : solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
    const auto stop = Clock::now();
    benchmark::DoNotOptimize(status);
    if (status != QpStatus::kOk) state.SkipWithError("a cycle's problem was not solved");
    if (seconds.size() < seconds.capacity()) {
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
    }
    qp_iterations += solver.iterations();
  }
  ReportPercentiles(state, seconds, qp_iterations);
}

void BM_ControlCyclesCold(benchmark::State& state) { RunCycles(state, false); }
void BM_ControlCyclesWarm(benchmark::State& state) { RunCycles(state, true); }

BENCHMARK(BM_ForceDistributionSoft)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForceDistributionWrenchEquality)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForceDistributionSoftThreeLegs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlCyclesCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlCyclesWarm)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surefoot::wbc

BENCHMARK_MAIN();
