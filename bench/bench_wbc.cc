// One WBC cycle (balance modes + WholeBodyController: kinematics, RNEA, desired wrench, the
// force-distribution QP, torques) and one estimation cycle (Estimator::Update: kinematics, RNEA,
// contact forces, detector, Kalman filter, CRBA + momentum observer, surface normal), on the
// Aliengo standing with seeded sensor noise; the three-leg benchmark holds a foot up (3 stance
// legs). Each benchmark times every call itself and reports the median and the 99th percentile
// (counters median_us, p99_us).
//
//   build/release/bench/bench_wbc

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "config/config_loader.h"
#include "estimation/estimator.h"
#include "tests/wbc/wbc_test_util.h"
#include "wbc/balance_modes.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::nanoseconds kPeriod{4'000'000};

void ReportPercentiles(benchmark::State& state, std::vector<double>& seconds) {
  if (seconds.empty()) return;
  const auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(seconds.size() - 1));
    std::nth_element(seconds.begin(), seconds.begin() + static_cast<std::ptrdiff_t>(k), seconds.end());
    return seconds[k] * 1e6;
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = *std::max_element(seconds.begin(), seconds.end()) * 1e6;
}

// A noisy measurement of the robot standing at the nominal stance with joint torques `tau`.
hal::RobotState Measure(std::chrono::nanoseconds stamp, const model::Vector12& tau,
                        std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  hal::RobotState state;
  state.stamp = stamp;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int j = 0; j < model::kNumJoints; ++j) {
    state.joints[static_cast<std::size_t>(j)] =
        hal::JointState{q[j] + 2e-4 * noise(*rng), 0.02 * noise(*rng), tau[j] + 0.1 * noise(*rng),
                        30.0, hal::kJointOk};
  }
  state.imu.quaternion_WB = {1.0, 1e-3 * noise(*rng), 1e-3 * noise(*rng), 1e-3 * noise(*rng)};
  state.imu.gyro_B = {3e-3 * noise(*rng), 3e-3 * noise(*rng), 3e-3 * noise(*rng)};
  state.imu.accel_B = {0.05 * noise(*rng), 0.05 * noise(*rng), 9.81 + 0.05 * noise(*rng)};
  state.imu.valid = true;
  return state;
}

struct Loop {
  Loop()
      : config(config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml")),
        estimator(testing::Aliengo(), config.estimation),
        wbc(testing::Aliengo(), config.wbc),
        modes(testing::Aliengo(), config.balance, config.gait.nominal_height_m),
        rng(2025) {
    estimator.Reset(Measure(stamp, tau, &rng), true);
    modes.Start(estimator.estimate());
  }
  // Runs closed-loop (the WBC's torques are the next measurement's) until the modes hold a foot.
  void LiftFoot(int leg) {
    modes.RequestLiftFoot(leg);
    while (modes.phase() != LiftPhase::kHold) Cycle();
  }
  void Cycle() {
    stamp += kPeriod;
    const estimation::EstimatedState& estimate =
        estimator.Update(Measure(stamp, tau, &rng), modes.planned_stance());
    tau = wbc.Update(estimate, modes.Update(estimate, wbc.output())).tau;
  }

  config::ControllerConfig config;
  estimation::Estimator estimator;
  WholeBodyController wbc;
  BalanceModes modes;
  std::mt19937_64 rng;
  std::chrono::nanoseconds stamp{0};
  model::Vector12 tau = model::Vector12::Zero();
};

void RunWbc(benchmark::State& state, int lifted_leg) {
  Loop loop;
  if (lifted_leg >= 0) loop.LiftFoot(lifted_leg);
  std::vector<double> seconds;
  seconds.reserve(1 << 20);
  for (auto _ : state) {
    state.PauseTiming();
    loop.stamp += kPeriod;
    const estimation::EstimatedState& estimate =
        loop.estimator.Update(Measure(loop.stamp, loop.tau, &loop.rng), loop.modes.planned_stance());
    state.ResumeTiming();
    const auto start = Clock::now();
    const WbcOutput& output = loop.wbc.Update(estimate, loop.modes.Update(estimate, loop.wbc.output()));
    const auto stop = Clock::now();
    loop.tau = output.tau;
    benchmark::DoNotOptimize(loop.tau);
    if (seconds.size() < seconds.capacity()) {
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
    }
  }
  ReportPercentiles(state, seconds);
}

void BM_WbcCycleStand(benchmark::State& state) { RunWbc(state, -1); }
void BM_WbcCycleThreeLegs(benchmark::State& state) { RunWbc(state, 1); }

void BM_EstimatorCycle(benchmark::State& state) {
  Loop loop;
  std::vector<double> seconds;
  seconds.reserve(1 << 20);
  for (auto _ : state) {
    state.PauseTiming();
    loop.stamp += kPeriod;
    const hal::RobotState measured = Measure(loop.stamp, loop.tau, &loop.rng);
    state.ResumeTiming();
    const auto start = Clock::now();
    const estimation::EstimatedState& estimate = loop.estimator.Update(measured, loop.modes.planned_stance());
    const auto stop = Clock::now();
    benchmark::DoNotOptimize(estimate.base.v_WB);
    state.PauseTiming();
    loop.tau = loop.wbc.Update(estimate, loop.modes.Update(estimate, loop.wbc.output())).tau;
    state.ResumeTiming();
    if (seconds.size() < seconds.capacity()) {
      seconds.push_back(std::chrono::duration<double>(stop - start).count());
    }
  }
  ReportPercentiles(state, seconds);
}

BENCHMARK(BM_WbcCycleStand)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WbcCycleThreeLegs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimatorCycle)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surefoot::wbc

BENCHMARK_MAIN();
