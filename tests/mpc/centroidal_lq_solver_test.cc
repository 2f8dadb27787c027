// The structured LQ solver of the SQP (mpc/sqp/centroidal_lq_solver.h) against the generic
// Riccati recursion (itself tested against a dense KKT solve, riccati_test.cc): on seeded random
// problems with the centroidal structure, on the SQP's own linearisations of the crawl, and on a
// stage that breaks the structure.

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/centroidal_lq_solver.h"
#include "mpc/sqp/riccati.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

using Stage = LqStage<kStateDim, kInputDim>;

struct Lq {
  std::vector<Stage> stages;
  LqTerminal<kStateDim> terminal;
  StateVector dx0 = StateVector::Zero();
};

// A random LQ problem with the structure of the centroidal model's linearisation: A = I but for
// rows 3..11, B nonzero in the force block (rows 0..5) and h I on the joint velocities, and the
// equalities of a crawl's modes (per leg: three rows on the joint velocities in stance; in swing
// three rows on the force, which do not depend on dx, and one on the joint velocities).
Lq MakeStructuredLq(int num_stages, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto fill = [&](auto&& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = n01(rng);
  };
  const double h = 0.015;
  Lq lq;
  lq.stages.resize(static_cast<std::size_t>(num_stages));
  for (int k = 0; k < num_stages; ++k) {
    Stage& s = lq.stages[static_cast<std::size_t>(k)];
    s.A.setIdentity();
    Eigen::Matrix<double, 9, kStateDim> F;
    fill(F);
    s.A.middleRows<9>(3) += h * F;
    s.B.setZero();
    Eigen::Matrix<double, 6, 12> Bf;
    fill(Bf);
    s.B.topLeftCorner<6, 12>() = h * Bf;
    s.B.bottomRightCorner<12, 12>() = h * Eigen::Matrix<double, 12, 12>::Identity();
    fill(s.b);
    Eigen::Matrix<double, 48, 48> M;
    fill(M);
    const Eigen::Matrix<double, 48, 48> H =
        M * M.transpose() + 0.1 * Eigen::Matrix<double, 48, 48>::Identity();
    s.Q = H.topLeftCorner<24, 24>();
    s.S = H.bottomLeftCorner<24, 24>();
    s.R = H.bottomRightCorner<24, 24>();
    fill(s.q);
    fill(s.r);
    const int swing = k % 5 == 4 ? -1 : k % 4;  // every fifth stage: all feet in stance
    int row = 0;
    s.C.setZero();
    s.D.setZero();
    for (int leg = 0; leg < 4; ++leg) {
      if (leg != swing) {
        for (int i = 0; i < 3; ++i, ++row) {
          for (int c = 0; c < kStateDim; ++c) s.C(row, c) = n01(rng);
          for (int c = 0; c < 3; ++c) s.D(row, idx::LegJointVelocities(leg) + c) = n01(rng);
          s.e(row) = n01(rng);
        }
      } else {
        for (int i = 0; i < 3; ++i, ++row) {
          s.D(row, idx::Force(leg) + i) = 1.0;
          s.e(row) = n01(rng);
        }
        for (int c = 0; c < kStateDim; ++c) s.C(row, c) = n01(rng);
        for (int c = 0; c < 3; ++c) s.D(row, idx::LegJointVelocities(leg) + c) = n01(rng);
        s.e(row) = n01(rng);
        ++row;
      }
    }
    s.nc = row;
  }
  Eigen::Matrix<double, 24, 24> M;
  fill(M);
  lq.terminal.Q = M * M.transpose();
  fill(lq.terminal.q);
  fill(lq.dx0);
  return lq;
}

// Largest difference between the two solvers' steps, relative to the step's size.
double RelativeDifference(const Lq& lq, CentroidalLqSolver* structured) {
  const int n = static_cast<int>(lq.stages.size());
  RiccatiSolver<kStateDim, kInputDim> generic(n);
  std::vector<StateVector> dx_a(static_cast<std::size_t>(n + 1)), dx_b(dx_a.size());
  std::vector<InputVector> du_a(static_cast<std::size_t>(n)), du_b(du_a.size());
  EXPECT_EQ(generic.Solve(lq.stages.data(), lq.terminal, lq.dx0, dx_a.data(), du_a.data()),
            LqStatus::kOk);
  EXPECT_EQ(structured->Solve(lq.stages.data(), lq.terminal, lq.dx0, dx_b.data(), du_b.data()),
            LqStatus::kOk);
  double diff = 0.0, size = 0.0;
  for (std::size_t k = 0; k < dx_a.size(); ++k) {
    diff = std::max(diff, (dx_a[k] - dx_b[k]).lpNorm<Eigen::Infinity>());
    size = std::max(size, dx_a[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 0; k < du_a.size(); ++k) {
    diff = std::max(diff, (du_a[k] - du_b[k]).lpNorm<Eigen::Infinity>());
    size = std::max(size, du_a[k].lpNorm<Eigen::Infinity>());
  }
  return diff / size;
}

TEST(CentroidalLqSolverTest, RandomStructuredProblemsMatchTheGenericRecursion) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Lq lq = MakeStructuredLq(20, seed);
    for (const Stage& s : lq.stages) ASSERT_TRUE(CentroidalLqSolver::HasStructure(s));
    CentroidalLqSolver solver(20);
    EXPECT_LT(RelativeDifference(lq, &solver), 1e-9) << "seed " << seed;
    EXPECT_TRUE(solver.last_solve_structured());
  }
}

TEST(CentroidalLqSolverTest, AStageOutsideTheStructureIsSolvedByTheGenericRecursion) {
  Lq lq = MakeStructuredLq(12, 7);
  // An equality row on two legs' joint velocities.
  Stage& s = lq.stages[5];
  s.D(0, idx::LegJointVelocities(3)) = 0.5;
  ASSERT_FALSE(CentroidalLqSolver::HasStructure(s));
  CentroidalLqSolver solver(12);
  EXPECT_LT(RelativeDifference(lq, &solver), 1e-12);
  EXPECT_FALSE(solver.last_solve_structured());
  // And a stage whose B couples forces to the joints.
  lq = MakeStructuredLq(12, 8);
  lq.stages[2].B(14, 1) = 1e-3;
  ASSERT_FALSE(CentroidalLqSolver::HasStructure(lq.stages[2]));
  EXPECT_LT(RelativeDifference(lq, &solver), 1e-12);
  EXPECT_FALSE(solver.last_solve_structured());
}

TEST(CentroidalLqSolverTest, DependentRowsInAGroupAreReported) {
  Lq lq = MakeStructuredLq(6, 9);
  Stage& s = lq.stages[3];  // leg 3 swings here: rows 9..11 are its force, 12 its joint velocity
  ASSERT_EQ(s.nc, 13);
  s.D.row(1) = s.D.row(0);  // two equal rows on leg 0's joint velocities
  s.C.row(1) = s.C.row(0);
  CentroidalLqSolver solver(6);
  std::vector<StateVector> dx(7);
  std::vector<InputVector> du(6);
  EXPECT_EQ(solver.Solve(lq.stages.data(), lq.terminal, lq.dx0, dx.data(), du.data()),
            LqStatus::kRankDeficientConstraints);
}

// The SQP's real-time iterations along a crawl give the same iterates with either LQ solver.
TEST(CentroidalLqSolverTest, SqpIteratesAlongACrawlMatchTheGenericRecursion) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  const StateVector x0 = testing::NominalStandingState();
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 0;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  problem.plan = MakeCrawlPlan(testing::AliengoCentroidal(), x0, 0.0, gait, request);
  SqpSettings settings = MakeSqpSettings(mpc);
  settings.lq_solver = LqSolverKind::kStructured;
  SqpSolver structured(problem, mpc, settings);
  settings.lq_solver = LqSolverKind::kGeneric;
  SqpSolver generic(problem, mpc, settings);
  StateVector x = x0;
  double worst = 0.0;
  for (int step = 0; step < 120; ++step) {  // 1.2 s: standing, then FR's swing
    const double t = 0.01 * step;
    ASSERT_TRUE(IsUsable(structured.Solve(t, x))) << "t = " << t;
    ASSERT_TRUE(IsUsable(generic.Solve(t, x))) << "t = " << t;
    ASSERT_TRUE(structured.lq_solver().last_solve_structured()) << "t = " << t;
    for (int k = 0; k < structured.policy().num_nodes(); ++k) {
      const auto s = static_cast<std::size_t>(k);
      worst = std::max(worst, (structured.policy().states()[s] - generic.policy().states()[s])
                                  .lpNorm<Eigen::Infinity>());
      worst = std::max(worst, 1e-3 * (structured.policy().inputs()[s] - generic.policy().inputs()[s])
                                         .lpNorm<Eigen::Infinity>());
    }
    x = structured.policy().CalcState(t + 0.01);
  }
  EXPECT_LT(worst, 1e-9);
}

// The worker pool changes who computes a stage, not what: the same iterates bit for bit.
TEST(CentroidalLqSolverTest, TwoThreadsGiveTheSameIteratesAsOne) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  const StateVector x0 = testing::NominalStandingState();
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 2;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  problem.plan = MakeCrawlPlan(testing::AliengoCentroidal(), x0, 0.0, gait, request);
  SqpSettings settings = MakeSqpSettings(mpc);
  settings.iterations = 2;
  SqpSolver one(problem, mpc, settings);
  settings.threads = 2;
  SqpSolver two(problem, mpc, settings);
  StateVector x = x0;
  for (int step = 0; step < 100; ++step) {
    const double t = 0.01 * step;
    ASSERT_EQ(one.Solve(t, x), two.Solve(t, x)) << "t = " << t;
    ASSERT_EQ(one.info().cost, two.info().cost) << "t = " << t;
    for (int k = 0; k < one.policy().num_nodes(); ++k) {
      const auto s = static_cast<std::size_t>(k);
      ASSERT_TRUE(one.policy().states()[s] == two.policy().states()[s]) << "t = " << t << ", node " << k;
      ASSERT_TRUE(one.policy().inputs()[s] == two.policy().inputs()[s]) << "t = " << t << ", node " << k;
    }
    x = one.policy().CalcState(t + 0.01);
  }
}

TEST(CentroidalLqSolverTest, ThreadCountsOutsideThePoolsRangeAreRefused) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  SqpSettings settings = MakeSqpSettings(mpc);
  for (int threads : {0, WorkerPool::kMaxThreads + 1}) {
    settings.threads = threads;
    try {
      SqpSolver solver(problem, mpc, settings);
      ADD_FAILURE() << "threads = " << threads << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("threads = " + std::to_string(threads)), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace surefoot::mpc
