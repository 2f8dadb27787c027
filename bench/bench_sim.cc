// Real-time factor of the simulator: the plank scenario (config/scenarios/planks.yaml, seed 1) with
// the robot standing under the stand controller, in lock-step as `surefoot-sim run` steps it
// (controller 250 Hz, physics 1 kHz), without telemetry. Counter sim_s_per_s is simulated seconds
// per wall-clock second (the real-time factor), sim_s_per_cpu_s the same per second of the
// thread's CPU time; the target is >= 5 on one core. Each repetition
// builds a fresh world (not timed) and runs 5 simulated seconds; read the median.
//
//   build/release/bench/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <time.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "sim/scenario.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"
#include "sim/stand_controller.h"

namespace surefoot::sim {
namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void RunPlanksStanding(benchmark::State& state, bool quick_step, double seconds) {
  const Scenario scenario = LoadScenario(SUREFOOT_SOURCE_DIR "/config/scenarios/planks.yaml");
  const config::ControllerConfig controller_config =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  SimConfig config = LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml");
  config.world.quick_step = quick_step;
  const model::RobotModel model =
      model::RobotModel::LoadFromFile(SUREFOOT_SOURCE_DIR "/config/aliengo.urdf");
  const model::Vector12 q = model::NominalStanceJoints();
  const int cycles = static_cast<int>(seconds * 250.0);
  int contacts = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Simulation sim(model, config, scenario.terrain, scenario.start, q, 1);
    StandController controller(model, controller_config.stand_up, q);
    SimHardware& hardware = sim.hardware();
    hardware.Init();
    hardware.Configure();
    hal::RobotState measured;
    hal::RobotCommand command;
    hardware.Read(&measured);
    controller.Reset(measured);
    hardware.Activate();
    state.ResumeTiming();
    const double cpu_start = ThreadCpuSeconds();
    for (int cycle = 0; cycle < cycles; ++cycle) {
      hardware.Read(&measured);
      controller.Step(measured.stamp, measured, &command);
      hardware.Write(command);
      for (int k = 0; k < 4; ++k) sim.Step();
    }
    cpu_s += ThreadCpuSeconds() - cpu_start;
    contacts = sim.world().num_contacts();
    benchmark::DoNotOptimize(sim.robot().truth().X_WB);
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(
      seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // The same per second of this thread's CPU time: the figure on an idle core of a busy machine.
  state.counters["sim_s_per_cpu_s"] = seconds * static_cast<double>(state.iterations()) / cpu_s;
  state.counters["contacts"] = contacts;
}

void BM_PlanksStandingQuickStep(benchmark::State& state) { RunPlanksStanding(state, true, 5.0); }
void BM_PlanksStandingWorldStep(benchmark::State& state) { RunPlanksStanding(state, false, 1.0); }

BENCHMARK(BM_PlanksStandingQuickStep)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_PlanksStandingWorldStep)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace surefoot::sim

BENCHMARK_MAIN();
