// The probing walk's two computations, timed call by call, median and p99:
//  - BM_StridePlannerSolve: the stride TO as the daemon's planner thread runs it
//    (probing::StridePlanner::Solve on Ipopt), on the request the state machine's SEND makes for
//    each leg's first turn from the nominal stance, cycling through the four legs; also Ipopt's
//    iterations;
//  - BM_ProbingMachineStep: one ProbingMachine::Step as the 100 Hz mpc thread runs it, along a
//    rigid-ground probing walk on the kinematic rig of the unit tests (tests/probing/
//    probing_rig.h), whose own bookkeeping is outside the timed call;
//  - BM_ProbingWalkerStep: the machine, the plan and one real-time SQP iteration together
//    (ProbingWalker::Step), the mpc thread's whole cycle while probing, in closed loop on the
//    centroidal model (the state follows the policy), the TO answered by the StridePlanner
//    outside the timed call.
//   build/release/bench/bench_probing --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "probing/probing_walker.h"
#include "probing/stride_planner.h"
#include "tests/probing/probing_rig.h"

namespace surefoot::probing {
namespace {

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size()));
  return v[std::min(v.size() - 1, i)];
}

const model::RobotModel& Robot() {
  static const model::RobotModel robot =
      model::RobotModel::LoadFromFile(SUREFOOT_SOURCE_DIR "/config/aliengo.urdf");
  return robot;
}

const config::ControllerConfig& Config() {
  static const config::ControllerConfig cfg =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  return cfg;
}

// The state machine's first request for `leg` from the nominal stance at the origin.
StrideRequest FirstRequest(const mpc::CentroidalModel& model, int leg) {
  const model::Vector12 q = model::NominalStanceJoints();
  const mpc::StateVector x0 = model.MakeState(
      mpc::Vector3(0.0, 0.0, model::CalcStandingHeight(Robot(), q)), mpc::Vector3::Zero(), q);
  mpc::NodeKinematics kin;
  model.CalcKinematics(x0, mpc::InputVector::Zero(), false, &kin);
  StrideRequest r;
  r.id = 1;
  r.t0 = 0.0;
  r.x0 = x0;
  r.leg = leg;
  r.target_pose << x0.segment<3>(mpc::idx::kBasePosition), 0.0, 0.0, 0.0;
  r.target_pose[0] += Config().gait.target_distance_m;
  for (std::size_t l = 0; l < 4; ++l) {
    r.p_ref_WF[l] = kin.p_WF[l] + mpc::Vector3(Config().gait.target_distance_m, 0.0, 0.0);
  }
  return r;
}

void BM_StridePlannerSolve(benchmark::State& state) {
  const mpc::CentroidalModel model(Robot(), model::NominalStanceJoints());
  StridePlanner planner(model, Config().mpc, Config().gait);
  std::vector<double> ms;
  std::vector<double> iterations;
  int leg = 0;
  StrideResponse response;
  for (auto _ : state) {
    const StrideRequest request = FirstRequest(model, leg);
    const auto begin = std::chrono::steady_clock::now();
    planner.Solve(request, &response);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
    iterations.push_back(response.iterations);
    if (!response.usable()) state.SkipWithError("the stride TO failed");
    leg = (leg + 1) % 4;
  }
  state.counters["median_ms"] = Quantile(ms, 0.5);
  state.counters["p99_ms"] = Quantile(ms, 0.99);
  state.counters["median_iterations"] = Quantile(iterations, 0.5);
}
BENCHMARK(BM_StridePlannerSolve)->Unit(benchmark::kMillisecond)->Iterations(40);

void BM_ProbingMachineStep(benchmark::State& state) {
  testing::ProbingRig rig;
  rig.Start();
  std::vector<double> us;
  us.reserve(1 << 16);
  for (auto _ : state) {
    // The rig's step with the machine's own timed inside: time the machine on the rig's inputs.
    const ProbingInput in = rig.Input();
    ProbingMachine copy = rig.machine();
    const auto begin = std::chrono::steady_clock::now();
    copy.Step(in, nullptr);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin).count());
    benchmark::DoNotOptimize(copy.motion());
    rig.Step();
  }
  state.counters["median_us"] = Quantile(us, 0.5);
  state.counters["p99_us"] = Quantile(us, 0.99);
  state.counters["walked_s"] = rig.t();
}
BENCHMARK(BM_ProbingMachineStep)->Unit(benchmark::kMicrosecond)->Iterations(6000);

void BM_ProbingWalkerStep(benchmark::State& state) {
  const mpc::CentroidalModel model(Robot(), model::NominalStanceJoints());
  ProbingWalker walker(model, Config());
  StridePlanner planner(model, Config().mpc, Config().gait);
  const model::Vector12 q = model::NominalStanceJoints();
  mpc::StateVector x = model.MakeState(
      mpc::Vector3(0.0, 0.0, model::CalcStandingHeight(Robot(), q)), mpc::Vector3::Zero(), q);
  estimation::EstimatedState estimate;
  auto input_of = [&](const mpc::StateVector& s, double t) {
    mpc::NodeKinematics kin;
    model.CalcKinematics(s, mpc::InputVector::Zero(), false, &kin);
    estimate.base.X_WB.linear() = kin.R_WB;
    estimate.base.X_WB.translation() = s.segment<3>(mpc::idx::kBasePosition);
    estimate.q = s.segment<12>(mpc::idx::kJoints);
    for (std::size_t l = 0; l < 4; ++l) {
      estimate.p_WF[l] = kin.p_WF[l];
      estimate.f_WF[l] = mpc::Vector3(0.0, 0.0, 60.0);
      estimate.in_contact[l] = true;
    }
    estimate.p_WCm = kin.r_com;
    estimate.surface_normal_W = mpc::Vector3::UnitZ();
    estimate.surface_point_W = mpc::Vector3(0.0, 0.0, kin.p_WF[0].z());
    return MakeProbingInput(model, estimate, t);
  };
  double t = 0.0;
  walker.Walk(input_of(x, t), Vector2::UnitX());
  StrideResponse response;
  std::uint64_t answered = 0;
  std::vector<double> ms;
  ms.reserve(1 << 16);
  for (auto _ : state) {
    const ProbingInput in = input_of(x, t);
    const auto begin = std::chrono::steady_clock::now();
    walker.Step(in, x, answered != 0 ? &response : nullptr);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
    if (walker.request().id != answered) {  // the planner thread's part, untimed
      planner.Solve(walker.request(), &response);
      answered = walker.request().id;
    }
    x = walker.solution().policy.CalcState(t + 0.01);
    t += 0.01;
  }
  state.counters["median_ms"] = Quantile(ms, 0.5);
  state.counters["p99_ms"] = Quantile(ms, 0.99);
  state.counters["walked_s"] = t;
}
BENCHMARK(BM_ProbingWalkerStep)->Unit(benchmark::kMillisecond)->Iterations(600);

}  // namespace
}  // namespace surefoot::probing

BENCHMARK_MAIN();
