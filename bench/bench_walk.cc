// One CrawlWalker::Step (keeping the rolling crawl plan ahead of the horizon, then one real-time
// SQP iteration of the 67-stage MPC) as the 100 Hz MPC thread runs it, along a continuous
// forward crawl in closed loop on the centroidal model (the state follows the policy). Records
// every call's wall time and thread CPU time and reports their median and p99.
//   build/release/bench/bench_walk --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <time.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "mpc/walk/crawl_walker.h"

namespace surefoot::mpc {
namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double Quantile(const std::vector<double>& sorted, double q) {
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size()));
  return sorted[std::min(sorted.size() - 1, i)];
}

void BM_CrawlWalkerStep(benchmark::State& state) {
  static const model::RobotModel robot =
      model::RobotModel::LoadFromFile(SUREFOOT_SOURCE_DIR "/config/aliengo.urdf");
  const config::ControllerConfig cfg =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  const model::Vector12 q = model::NominalStanceJoints();
  const CentroidalModel model(robot, q);
  CrawlWalker walker(model, cfg.mpc, cfg.gait);
  StateVector x = model.MakeState(Vector3(0.0, 0.0, model::CalcStandingHeight(robot, q)),
                                  Vector3::Zero(), q);
  walker.Stand(0.0, x);
  walker.Walk(0.0, x, Eigen::Vector2d(1.0, 0.0));
  walker.WarmUp(0.0, x, 5);
  std::vector<double> wall_ms, cpu_ms;
  wall_ms.reserve(1 << 20);
  cpu_ms.reserve(1 << 20);
  double t = 0.0;
  for (auto _ : state) {
    const double cpu_begin = ThreadCpuMs();
    const auto begin = std::chrono::steady_clock::now();
    const SqpStatus status = walker.Step(t, x);
    const auto end = std::chrono::steady_clock::now();
    cpu_ms.push_back(ThreadCpuMs() - cpu_begin);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(end - begin).count());
    benchmark::DoNotOptimize(status);
    x = walker.solution().policy.CalcState(t + 0.01);
    t += 0.01;
  }
  std::sort(wall_ms.begin(), wall_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  state.counters["median_ms"] = Quantile(wall_ms, 0.5);
  state.counters["p99_ms"] = Quantile(wall_ms, 0.99);
  state.counters["cpu_median_ms"] = Quantile(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = Quantile(cpu_ms, 0.99);
  state.counters["walked_s"] = t;
}
BENCHMARK(BM_CrawlWalkerStep)->Unit(benchmark::kMillisecond)->Iterations(1200);

}  // namespace
}  // namespace surefoot::mpc

BENCHMARK_MAIN();
