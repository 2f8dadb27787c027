// Proves that DenseQpSolver::Solve allocates nothing. This executable compiles the solver's
// source itself with EIGEN_RUNTIME_NO_MALLOC and assertions on (see CMakeLists.txt), so that any
// Eigen heap allocation inside Solve aborts; a counting operator new catches every other one.

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "tests/wbc/qp_test_problems.h"
#include "wbc/qp/dense_qp_solver.h"

#include "tests/testing/counting_new.h"

namespace surefoot::wbc {
namespace {

using testing::MakeForceDistributionQp;
using testing::MakeRandomFeasibleQp;
using testing::QpProblem;

TEST(DenseQpSolverNoAllocTest, TheGuardsCatchAnAllocation) {
  {
    NoAllocationScope scope;
    int* p = new int(3);
    EXPECT_EQ(scope.news(), 1);
    delete p;
  }
  EXPECT_DEATH(
      {
        NoAllocationScope scope;
        Eigen::VectorXd v(64);
        v.setZero();
      },
      "heap allocation is forbidden");
}

TEST(DenseQpSolverNoAllocTest, SolveAllocatesNothing) {
  std::mt19937 rng(67);
  DenseQpSolver solver(12, 6, 24);
  // Dynamic-size problems of several shapes, and the WBC shape in fixed-size matrices.
  std::vector<QpProblem> problems;
  problems.push_back(MakeForceDistributionQp(4, false, rng));
  problems.push_back(MakeForceDistributionQp(4, true, rng));
  problems.push_back(MakeForceDistributionQp(3, false, rng));
  problems.push_back(MakeRandomFeasibleQp(12, 6, 24, rng));
  problems.push_back(MakeRandomFeasibleQp(5, 0, 0, rng));
  QpProblem infeasible = MakeRandomFeasibleQp(4, 1, 2, rng);
  infeasible.A_in.row(1) = -infeasible.A_in.row(0);
  infeasible.b_in[1] = -infeasible.b_in[0] + 1.0;  // a x >= b and a x <= b - 1
  const QpProblem& wbc = problems.front();
  const Eigen::Matrix<double, 12, 12> H = wbc.H;
  const Eigen::Matrix<double, 12, 1> g = wbc.g;
  const Eigen::Matrix<double, 0, 12> A_eq;
  const Eigen::Matrix<double, 0, 1> b_eq;
  const Eigen::Matrix<double, 24, 12> A_in = wbc.A_in;
  const Eigen::Matrix<double, 24, 1> b_in = wbc.b_in;
  std::vector<QpStatus> statuses;
  statuses.reserve(problems.size() + 3);
  NoAllocationScope scope;
  for (const QpProblem& p : problems) {
    statuses.push_back(solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in));
  }
  statuses.push_back(solver.Solve(infeasible.H, infeasible.g, infeasible.A_eq, infeasible.b_eq,
                                  infeasible.A_in, infeasible.b_in));
  statuses.push_back(solver.Solve(H, g, A_eq, b_eq, A_in, b_in));
  statuses.push_back(solver.Solve(H, g, A_eq, b_eq, A_in, b_in, solver.active_set()));
  EXPECT_EQ(scope.news(), 0);
  for (std::size_t k = 0; k + 3 < statuses.size(); ++k) EXPECT_EQ(statuses[k], QpStatus::kOk) << k;
  EXPECT_EQ(statuses[statuses.size() - 3], QpStatus::kInfeasible);
  EXPECT_EQ(statuses[statuses.size() - 2], QpStatus::kOk);
  EXPECT_EQ(statuses[statuses.size() - 1], QpStatus::kOk);
}

}  // namespace
}  // namespace surefoot::wbc
