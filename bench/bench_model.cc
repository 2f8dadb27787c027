// Cost of the model algorithms the 250 Hz / 100 Hz loops call, on config/aliengo.urdf at a fixed
// seeded random state.
//   build/release/bench/bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "model/algorithms.h"
#include "model/robot_model.h"

namespace surefoot::model {
namespace {

struct State {
  RobotModel model = RobotModel::LoadFromFile(std::string(SUREFOOT_SOURCE_DIR) + "/config/aliengo.urdf");
  RobotData data{model};
  Configuration config;
  Vector18 v;
  Vector18 vdot;

  State() {
    std::mt19937 rng(1);
    std::normal_distribution<double> normal;
    config.X_WB.linear() = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                               .normalized().toRotationMatrix();
    config.X_WB.translation() << 0.1, -0.2, 0.42;
    config.q = NominalStanceJoints();
    for (int i = 0; i < kNumJoints; ++i) config.q[i] += 0.1 * normal(rng);
    for (int i = 0; i < kNumDofs; ++i) {
      v[i] = normal(rng);
      vdot[i] = normal(rng);
    }
  }
};

State& Shared() {
  static State state;
  return state;
}

void BM_ForwardKinematicsAndFootJacobians(benchmark::State& bench) {
  State& s = Shared();
  for (auto _ : bench) {
    CalcForwardKinematics(s.model, s.config, &s.data);
    CalcFootJacobians(s.model, s.config, &s.data);
    benchmark::DoNotOptimize(s.data.J_WF);
  }
}
BENCHMARK(BM_ForwardKinematicsAndFootJacobians);

void BM_InverseDynamicsRnea(benchmark::State& bench) {
  State& s = Shared();
  for (auto _ : bench) {
    benchmark::DoNotOptimize(CalcInverseDynamics(s.model, s.config, s.v, s.vdot, kGravity_W, &s.data));
  }
}
BENCHMARK(BM_InverseDynamicsRnea);

void BM_MassMatrixCrba(benchmark::State& bench) {
  State& s = Shared();
  for (auto _ : bench) {
    CalcMassMatrix(s.model, s.config, &s.data);
    benchmark::DoNotOptimize(s.data.M);
  }
}
BENCHMARK(BM_MassMatrixCrba);

void BM_CentroidalMomentumMatrix(benchmark::State& bench) {
  State& s = Shared();
  for (auto _ : bench) benchmark::DoNotOptimize(CalcCentroidalMomentumMatrix(s.model, s.config, &s.data));
}
BENCHMARK(BM_CentroidalMomentumMatrix);

void BM_LegInverseKinematicsAllLegs(benchmark::State& bench) {
  State& s = Shared();
  std::array<Vector3, kNumLegs> targets;
  for (int leg = 0; leg < kNumLegs; ++leg) targets[leg] = CalcLegFootPosition(s.model, leg, s.config.q.segment<3>(3 * leg));
  for (auto _ : bench) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Vector3 q_leg;
      benchmark::DoNotOptimize(SolveLegInverseKinematics(s.model, leg, targets[leg], &q_leg));
      benchmark::DoNotOptimize(q_leg);
    }
  }
}
BENCHMARK(BM_LegInverseKinematicsAllLegs);

}  // namespace
}  // namespace surefoot::model

BENCHMARK_MAIN();
