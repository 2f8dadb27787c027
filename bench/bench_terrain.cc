// The terrain path's costs on the missing-planks field (config/scenarios/planks_missing.yaml,
// seed 1), with the robot standing at (1.05, 0.0) m so that its front-left foot's next touch-down
// falls into the missing plank of row 1:
//  - BM_VfaFourFootholds: terrain::AdaptAll for the four touch-downs of a stride, as SEND runs it;
//  - BM_VfaOneFoothold: terrain::Adapt for the front-left one alone;
//  - BM_ElevationMapRayCast: the simulated map's whole ray cast (2 m x 2 m, 2 cm cells, 2 x 2 rays
//    per cell), as the lock-step runner makes it at 10 Hz;
//  - BM_ElevationMapSweepSlice: the slice of it that surefootd --hal sim casts per physics step
//    on its rt thread (sim/sim_map_feed.h);
//  - BM_ToControllerMap: registering the map into the controller's frame.
// Each records every call's wall time and thread CPU time and reports their median and p99
// (counters in microseconds; on a loaded machine the CPU figures are the code's own cost).
//   build/release/bench/bench_terrain --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "config/config_loader.h"
#include "daemon/foothold_adapter.h"
#include "model/robot_model.h"
#include "sim/elevation_map.h"
#include "sim/sim_map_feed.h"
#include "sim/scenario.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"
#include "terrain/vfa.h"

namespace surefoot {
namespace {

double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

double Quantile(std::vector<double> samples, double q) {
  std::sort(samples.begin(), samples.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(samples.size()));
  return samples[std::min(samples.size() - 1, i)];
}

// Times one call of `fn`, wall and thread CPU, into the two lists.
template <typename Fn>
void Time(Fn&& fn, std::vector<double>* wall_us, std::vector<double>* cpu_us) {
  const double cpu_begin = ThreadCpuUs();
  const auto begin = std::chrono::steady_clock::now();
  fn();
  const auto end = std::chrono::steady_clock::now();
  cpu_us->push_back(ThreadCpuUs() - cpu_begin);
  wall_us->push_back(std::chrono::duration<double, std::micro>(end - begin).count());
}

void Report(benchmark::State& state, const std::vector<double>& wall_us,
            const std::vector<double>& cpu_us) {
  state.counters["median_us"] = Quantile(wall_us, 0.5);
  state.counters["p99_us"] = Quantile(wall_us, 0.99);
  state.counters["cpu_median_us"] = Quantile(cpu_us, 0.5);
  state.counters["cpu_p99_us"] = Quantile(cpu_us, 0.99);
}

// The field, the robot standing on it, its map and the four queries: built once.
struct Field {
  Field()
      : robot(config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml")),
        controller(config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml")),
        model(model::RobotModel::LoadFromFile(robot.urdf)),
        scenario(sim::LoadScenario(SUREFOOT_SOURCE_DIR "/config/scenarios/planks_missing.yaml")),
        sim_config(sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml")),
        simulation(model, sim_config, scenario.terrain, sim::StartPose{1.05, 0.0, 0.0},
                   model::Vector12(robot.nominal_stance.data()), 1),
        mapper(simulation.terrain(), scenario.elevation_map, sim::ElevationMapSeed(1)),
        map(std::make_unique<terrain::ElevationMap>()),
        settings(daemon::MakeVfaSettings(controller, model)) {
    const sim::RobotTruth& truth = simulation.robot().truth();
    mapper.Update(std::chrono::nanoseconds(0), truth.X_WB);
    sim::ToControllerMap(mapper.map(), truth.X_WB, truth.X_WB, 0.003, "odom", 1, map.get());
    const Eigen::Vector3d ahead(controller.gait.target_distance_m, 0.0, 0.0);
    for (int leg = 0; leg < 4; ++leg) {
      terrain::FootholdQuery& q = queries[static_cast<std::size_t>(leg)];
      q.leg = leg;
      q.p_liftoff_W = truth.p_WF[static_cast<std::size_t>(leg)];
      q.p_ref_W = q.p_liftoff_W + ahead;
      q.X_WB_touchdown = truth.X_WB;
      q.X_WB_touchdown.translation() += ahead;
    }
  }
  config::RobotConfig robot;
  config::ControllerConfig controller;
  model::RobotModel model;
  sim::Scenario scenario;
  sim::SimConfig sim_config;
  sim::Simulation simulation;
  sim::ElevationMapper mapper;
  std::unique_ptr<terrain::ElevationMap> map;
  terrain::VfaSettings settings;
  std::array<terrain::FootholdQuery, 4> queries;
};

Field& TheField() {
  static Field field;
  return field;
}

void BM_VfaFourFootholds(benchmark::State& state) {
  Field& f = TheField();
  auto out = std::make_unique<std::array<terrain::FootholdAdaptation, 4>>();
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    Time(
        [&] {
          terrain::AdaptAll(f.map.get(), f.settings, f.queries, std::chrono::nanoseconds(0), *out);
        },
        &wall, &cpu);
    benchmark::DoNotOptimize(out->data());
  }
  Report(state, wall, cpu);
  int adapted = 0, safe = 0;
  for (const auto& a : *out) {
    adapted += a.status == terrain::AdaptStatus::kAdapted ? 1 : 0;
    safe += a.safe_cells;
  }
  state.counters["adapted"] = adapted;
  state.counters["safe_cells"] = safe;
}
BENCHMARK(BM_VfaFourFootholds)->Unit(benchmark::kMicrosecond);

void BM_VfaOneFoothold(benchmark::State& state) {
  Field& f = TheField();
  auto out = std::make_unique<terrain::FootholdAdaptation>();
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    Time(
        [&] {
          terrain::Adapt(f.map.get(), f.settings, f.queries[1], std::chrono::nanoseconds(0),
                         out.get());
        },
        &wall, &cpu);
    benchmark::DoNotOptimize(out.get());
  }
  Report(state, wall, cpu);
  state.counters["safe_cells"] = out->safe_cells;
  state.counters["moved_mm"] = 1e3 * (out->p_W - out->p_ref_W).head<2>().norm();
}
BENCHMARK(BM_VfaOneFoothold)->Unit(benchmark::kMicrosecond);

void BM_ElevationMapRayCast(benchmark::State& state) {
  Field& f = TheField();
  const Eigen::Isometry3d X_WB = f.simulation.robot().truth().X_WB;
  std::vector<double> wall, cpu;
  static std::chrono::nanoseconds t(0);  // on across repetitions: every call is due
  bool cast = true;
  for (auto _ : state) {
    t += std::chrono::milliseconds(100);
    Time([&] { cast = f.mapper.Update(t, X_WB) && cast; }, &wall, &cpu);
  }
  Report(state, wall, cpu);
  if (!cast) state.SkipWithError("an update was not due");
}
BENCHMARK(BM_ElevationMapRayCast)->Unit(benchmark::kMillisecond);

void BM_ElevationMapSweepSlice(benchmark::State& state) {
  Field& f = TheField();
  const Eigen::Isometry3d X_WB = f.simulation.robot().truth().X_WB;
  // As SimMapFeed slices it: a sweep over 80 % of the 100 physics steps of a 10 Hz period.
  const int rows = f.mapper.map().rows;
  const int rows_per_step = static_cast<int>(std::ceil(rows / 80.0));
  std::vector<double> wall, cpu;
  static std::chrono::nanoseconds t(std::chrono::seconds(1000));  // after the ray-cast bench's
  for (auto _ : state) {
    if (!f.mapper.sweeping()) {
      t += std::chrono::milliseconds(100);
      if (!f.mapper.StartSweep(t, X_WB)) state.SkipWithError("a sweep was not due");
    }
    Time([&] { f.mapper.ContinueSweep(rows_per_step); }, &wall, &cpu);
  }
  Report(state, wall, cpu);
  state.counters["rows_per_step"] = rows_per_step;
}
BENCHMARK(BM_ElevationMapSweepSlice)->Unit(benchmark::kMicrosecond);

void BM_ToControllerMap(benchmark::State& state) {
  Field& f = TheField();
  const Eigen::Isometry3d X_WB = f.simulation.robot().truth().X_WB;
  auto map = std::make_unique<terrain::ElevationMap>();
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    Time([&] { sim::ToControllerMap(f.mapper.map(), X_WB, X_WB, 0.003, "odom", 1, map.get()); },
         &wall, &cpu);
    benchmark::DoNotOptimize(map.get());
  }
  Report(state, wall, cpu);
}
BENCHMARK(BM_ToControllerMap)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surefoot

BENCHMARK_MAIN();
