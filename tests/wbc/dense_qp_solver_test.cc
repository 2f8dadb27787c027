#include "wbc/qp/dense_qp_solver.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/wbc/ipopt_qp.h"
#include "tests/wbc/qp_test_problems.h"

namespace surefoot::wbc {
namespace {

using testing::CalcKktResiduals;
using testing::KktResiduals;
using testing::MakeForceDistributionQp;
using testing::MakeRandomFeasibleQp;
using testing::QpProblem;
using testing::SolveWithIpopt;

QpStatus SolveProblem(DenseQpSolver& solver, const QpProblem& p) {
  return solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
}

// Agreement with Ipopt: objective within 1e-6 relative, solution within 1e-5.
void ExpectMatchesIpopt(const DenseQpSolver& solver, const QpProblem& p) {
  const testing::IpoptQpResult reference = SolveWithIpopt(p);
  ASSERT_TRUE(reference.solved);
  EXPECT_NEAR(solver.objective(), reference.objective,
              1e-6 * std::max(1.0, std::abs(reference.objective)));
  EXPECT_LE((solver.x() - reference.x).lpNorm<Eigen::Infinity>(), 1e-5);
}

void ExpectKkt(const DenseQpSolver& solver, const QpProblem& p) {
  const Eigen::VectorXd x = solver.x();
  const KktResiduals k = CalcKktResiduals(p, x, solver.y_eq(), solver.lambda_in());
  const double scale = 1.0 + p.H.lpNorm<Eigen::Infinity>() * x.lpNorm<Eigen::Infinity>() +
                       p.g.lpNorm<Eigen::Infinity>();
  EXPECT_LE(k.stationarity, 1e-9 * scale);
  EXPECT_LE(k.equality, 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  EXPECT_LE(k.inequality, 1e-8 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  EXPECT_GE(k.min_multiplier, 0.0);
  EXPECT_LE(k.complementarity, 1e-8 * scale);
}

// Sizes of the random problems: up to the WBC's 12 variables, 6 equalities, 24 inequalities.
struct Sizes {
  int n;
  int m_eq;
  int m_in;
};

Sizes RandomSizes(std::mt19937& rng) {
  const int n = std::uniform_int_distribution<int>(1, 12)(rng);
  const int m_eq = std::uniform_int_distribution<int>(0, std::min(6, n - 1))(rng);
  const int m_in = std::uniform_int_distribution<int>(0, 24)(rng);
  return {n, m_eq, m_in};
}

TEST(DenseQpSolverTest, RandomFeasibleProblemsMatchIpopt) {
  std::mt19937 rng(20250101);
  DenseQpSolver solver(12, 6, 24);
  int active_total = 0;
  for (int trial = 0; trial < 150; ++trial) {
    SCOPED_TRACE(trial);
    const Sizes s = RandomSizes(rng);
    const QpProblem p = MakeRandomFeasibleQp(s.n, s.m_eq, s.m_in, rng);
    ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
    ExpectMatchesIpopt(solver, p);
    active_total += static_cast<int>(solver.active_set().size());
  }
  // The comparison means something only if inequalities were active.
  EXPECT_GT(active_total, 150);
}

TEST(DenseQpSolverTest, RandomFeasibleProblemsSatisfyKkt) {
  std::mt19937 rng(7);
  DenseQpSolver solver(12, 6, 24);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(trial);
    const Sizes s = RandomSizes(rng);
    const QpProblem p = MakeRandomFeasibleQp(s.n, s.m_eq, s.m_in, rng);
    ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
    ExpectKkt(solver, p);
  }
}

TEST(DenseQpSolverTest, ActiveSetHoldsWithEqualityAndInactiveHaveZeroMultiplier) {
  std::mt19937 rng(11);
  DenseQpSolver solver(12, 6, 24);
  const QpProblem p = MakeRandomFeasibleQp(10, 3, 24, rng);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  ASSERT_FALSE(solver.active_set().empty());
  const Eigen::VectorXd slack = p.A_in * solver.x() - p.b_in;
  std::vector<bool> active(24, false);
  for (int i : solver.active_set()) {
    active[static_cast<std::size_t>(i)] = true;
    EXPECT_NEAR(slack[i], 0.0, 1e-9);
  }
  for (int i = 0; i < 24; ++i) {
    if (!active[static_cast<std::size_t>(i)]) {
      EXPECT_EQ(solver.lambda_in()[i], 0.0);
    }
  }
}

TEST(DenseQpSolverTest, ForceDistributionProblemsMatchIpopt) {
  std::mt19937 rng(42);
  DenseQpSolver solver(12, 6, 24);
  int with_active_bounds = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(trial);
    const int legs = 3 + trial % 2;
    const QpProblem p = MakeForceDistributionQp(legs, /*wrench_equality=*/trial % 4 >= 2, rng);
    ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
    ExpectMatchesIpopt(solver, p);
    ExpectKkt(solver, p);
    if (!solver.active_set().empty()) ++with_active_bounds;
  }
  EXPECT_GE(with_active_bounds, 20);
}

TEST(DenseQpSolverTest, EqualityOnlyProblemsMatchClosedForm) {
  std::mt19937 rng(3);
  DenseQpSolver solver(12, 6, 0);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE(trial);
    const int n = std::uniform_int_distribution<int>(1, 12)(rng);
    const int m = std::uniform_int_distribution<int>(0, std::min(6, n))(rng);
    const QpProblem p = MakeRandomFeasibleQp(n, m, 0, rng);
    // [H -A^T; A 0] [x; y] = [-g; b]
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, m) = -p.A_eq.transpose();
    K.bottomLeftCorner(m, n) = p.A_eq;
    Eigen::VectorXd rhs(n + m);
    rhs << -p.g, p.b_eq;
    const Eigen::VectorXd xy = K.fullPivLu().solve(rhs);
    ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
    EXPECT_LE((solver.x() - xy.head(n)).lpNorm<Eigen::Infinity>(),
              1e-9 * (1.0 + xy.head(n).lpNorm<Eigen::Infinity>()));
    EXPECT_LE((solver.y_eq() - xy.tail(m)).lpNorm<Eigen::Infinity>(),
              1e-8 * (1.0 + xy.tail(m).lpNorm<Eigen::Infinity>()));
  }
}

TEST(DenseQpSolverTest, UnconstrainedProblemGivesNewtonPointWithoutIterations) {
  std::mt19937 rng(5);
  const QpProblem p = MakeRandomFeasibleQp(8, 0, 0, rng);
  DenseQpSolver solver(8, 0, 0);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  const Eigen::VectorXd expected = -p.H.llt().solve(p.g);
  EXPECT_LE((solver.x() - expected).lpNorm<Eigen::Infinity>(), 1e-10 * expected.norm());
  EXPECT_NEAR(solver.objective(), 0.5 * p.g.dot(expected), 1e-10 * std::abs(p.g.dot(expected)));
  EXPECT_EQ(solver.iterations(), 0);
}

TEST(DenseQpSolverTest, ContradictoryInequalitiesAreInfeasible) {
  std::mt19937 rng(13);
  DenseQpSolver solver(12, 6, 26);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(trial);
    const Sizes s = RandomSizes(rng);
    QpProblem p = MakeRandomFeasibleQp(s.n, s.m_eq, s.m_in, rng);
    // a^T x >= c + 1 and a^T x <= c: no x satisfies both.
    const Eigen::VectorXd a = testing::RandomNormal(s.n, 1, rng);
    const double c = testing::RandomNormal(1, 1, rng)(0);
    p.A_in.conservativeResize(s.m_in + 2, s.n);
    p.b_in.conservativeResize(s.m_in + 2);
    p.A_in.row(s.m_in) = a.transpose();
    p.b_in[s.m_in] = c + 1.0;
    p.A_in.row(s.m_in + 1) = -a.transpose();
    p.b_in[s.m_in + 1] = -c;
    EXPECT_EQ(SolveProblem(solver, p), QpStatus::kInfeasible);
  }
}

TEST(DenseQpSolverTest, EqualityContradictingInequalityIsInfeasible) {
  // x0 + x1 = 2, x0 <= 0, x1 <= 1.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.A_eq = (Eigen::MatrixXd(1, 2) << 1.0, 1.0).finished();
  p.b_eq = Eigen::VectorXd::Constant(1, 2.0);
  p.A_in = -Eigen::MatrixXd::Identity(2, 2);
  p.b_in = (Eigen::VectorXd(2) << 0.0, -1.0).finished();
  DenseQpSolver solver(2, 1, 2);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kInfeasible);
}

TEST(DenseQpSolverTest, InconsistentRedundantEqualitiesAreInfeasible) {
  std::mt19937 rng(17);
  QpProblem p = MakeRandomFeasibleQp(6, 2, 4, rng);
  p.A_eq.conservativeResize(3, 6);
  p.b_eq.conservativeResize(3);
  p.A_eq.row(2) = 2.0 * p.A_eq.row(0) - p.A_eq.row(1);
  p.b_eq[2] = 2.0 * p.b_eq[0] - p.b_eq[1] + 0.1;
  DenseQpSolver solver(6, 3, 4);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kInfeasible);
}

TEST(DenseQpSolverTest, ZeroRowInequalityThatCannotHoldIsInfeasible) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(3, 3);
  p.g = Eigen::VectorXd::Ones(3);
  p.A_eq.setZero(0, 3);
  p.b_eq.setZero(0);
  p.A_in = Eigen::MatrixXd::Zero(1, 3);  // 0 >= 1
  p.b_in = Eigen::VectorXd::Ones(1);
  DenseQpSolver solver(3, 0, 1);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kInfeasible);
}

TEST(DenseQpSolverTest, ConsistentRedundantEqualitiesGiveTheSameSolution) {
  std::mt19937 rng(19);
  const QpProblem p = MakeRandomFeasibleQp(8, 3, 12, rng);
  QpProblem redundant = p;
  redundant.A_eq.conservativeResize(5, 8);
  redundant.b_eq.conservativeResize(5);
  redundant.A_eq.row(3) = p.A_eq.row(1);  // a duplicate
  redundant.b_eq[3] = p.b_eq[1];
  redundant.A_eq.row(4) = 0.5 * p.A_eq.row(0) + 3.0 * p.A_eq.row(2);  // a combination
  redundant.b_eq[4] = 0.5 * p.b_eq[0] + 3.0 * p.b_eq[2];
  DenseQpSolver solver(8, 5, 12);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  const Eigen::VectorXd x = solver.x();
  ASSERT_EQ(SolveProblem(solver, redundant), QpStatus::kOk);
  EXPECT_LE((solver.x() - x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.norm()));
  ExpectKkt(solver, redundant);
}

TEST(DenseQpSolverTest, DuplicatedActiveInequalitiesGiveTheSameSolution) {
  std::mt19937 rng(23);
  const QpProblem p = MakeRandomFeasibleQp(6, 1, 10, rng);
  DenseQpSolver solver(6, 1, 20);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  ASSERT_GE(solver.active_set().size(), 2u);
  const Eigen::VectorXd x = solver.x();
  QpProblem doubled = p;
  doubled.A_in.resize(20, 6);
  doubled.A_in << p.A_in, p.A_in;
  doubled.b_in.resize(20);
  doubled.b_in << p.b_in, p.b_in;
  ASSERT_EQ(SolveProblem(solver, doubled), QpStatus::kOk);
  EXPECT_LE((solver.x() - x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.norm()));
  ExpectKkt(solver, doubled);
}

TEST(DenseQpSolverTest, DegenerateVertexOnMorePlanesThanVariables) {
  // min 1/2 |x - (-1, -3)|^2  s.t.  x0 >= 0, x1 >= 0, x0 + x1 >= 0, x0 - x1 >= 0: the optimum
  // (0, 0) lies on all four planes, of which at most two can be in the active set.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = (Eigen::VectorXd(2) << 1.0, 3.0).finished();
  p.A_eq.setZero(0, 2);
  p.b_eq.setZero(0);
  p.A_in.resize(4, 2);
  p.A_in << 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, -1.0;
  p.b_in = Eigen::VectorXd::Zero(4);
  DenseQpSolver solver(2, 0, 4);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  EXPECT_LE(solver.x().lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_NEAR(solver.objective(), 0.0, 1e-12);
  EXPECT_LE(solver.active_set().size(), 2u);
  ExpectKkt(solver, p);
}

TEST(DenseQpSolverTest, BoxBoundsActiveAtTheSolutionClampTheUnconstrainedMinimum) {
  // With diagonal H the solution of lb <= x <= ub is the clamped unconstrained minimum.
  std::mt19937 rng(29);
  constexpr int kN = 12;
  const Eigen::VectorXd h =
      Eigen::VectorXd::Constant(kN, 1.0) + testing::RandomNormal(kN, 1, rng).cwiseAbs();
  QpProblem p;
  p.H = h.asDiagonal();
  p.g = 3.0 * testing::RandomNormal(kN, 1, rng);
  p.A_eq.setZero(0, kN);
  p.b_eq.setZero(0);
  p.A_in.resize(2 * kN, kN);
  p.A_in << Eigen::MatrixXd::Identity(kN, kN), -Eigen::MatrixXd::Identity(kN, kN);
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(kN, -1.0);
  const Eigen::VectorXd ub = Eigen::VectorXd::Constant(kN, 1.0);
  p.b_in.resize(2 * kN);
  p.b_in << lb, -ub;
  const Eigen::VectorXd unconstrained = -p.g.cwiseQuotient(h);
  const Eigen::VectorXd expected = unconstrained.cwiseMax(lb).cwiseMin(ub);
  const auto clamped =
      (unconstrained.array() < lb.array() || unconstrained.array() > ub.array()).count();
  ASSERT_GE(clamped, 3);  // the seed gives a problem with several active bounds
  DenseQpSolver solver(kN, 0, 2 * kN);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  EXPECT_LE((solver.x() - expected).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(static_cast<Eigen::Index>(solver.active_set().size()), clamped);
}

TEST(DenseQpSolverTest, ConstraintThroughTheUnconstrainedMinimumHasZeroMultiplier) {
  // min 1/2 |x - (1, 2)|^2  s.t.  x0 + x1 >= 3: the unconstrained minimum is on the boundary.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = (Eigen::VectorXd(2) << -1.0, -2.0).finished();
  p.A_eq.setZero(0, 2);
  p.b_eq.setZero(0);
  p.A_in = (Eigen::MatrixXd(1, 2) << 1.0, 1.0).finished();
  p.b_in = Eigen::VectorXd::Constant(1, 3.0);
  DenseQpSolver solver(2, 0, 1);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  EXPECT_NEAR(solver.x()[0], 1.0, 1e-12);
  EXPECT_NEAR(solver.x()[1], 2.0, 1e-12);
  EXPECT_NEAR(solver.lambda_in()[0], 0.0, 1e-12);
}

TEST(DenseQpSolverTest, IndefiniteHessianIsReported) {
  std::mt19937 rng(31);
  QpProblem p = MakeRandomFeasibleQp(4, 1, 3, rng);
  p.H(2, 2) = -1.0;
  DenseQpSolver solver(4, 1, 3);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kNotPositiveDefinite);
}

TEST(DenseQpSolverTest, SingularHessianIsReported) {
  std::mt19937 rng(37);
  QpProblem p = MakeRandomFeasibleQp(5, 0, 3, rng);
  const Eigen::MatrixXd M = testing::RandomNormal(5, 3, rng);  // rank 3
  p.H = M * M.transpose();
  DenseQpSolver solver(5, 0, 3);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kNotPositiveDefinite);
}

TEST(DenseQpSolverTest, NonFiniteInputIsReported) {
  std::mt19937 rng(41);
  QpProblem p = MakeRandomFeasibleQp(5, 1, 3, rng);
  p.b_in[1] = std::numeric_limits<double>::quiet_NaN();
  DenseQpSolver solver(5, 1, 3);
  EXPECT_EQ(SolveProblem(solver, p), QpStatus::kNonFiniteInput);
}

TEST(DenseQpSolverTest, IterationLimitIsReported) {
  std::mt19937 rng(43);
  const QpProblem p = MakeForceDistributionQp(4, false, rng);
  DenseQpSolver unlimited(12, 0, 24);
  ASSERT_EQ(SolveProblem(unlimited, p), QpStatus::kOk);
  ASSERT_GE(unlimited.iterations(), 2);
  DenseQpSolver limited(12, 0, 24, QpSettings{.max_iterations = unlimited.iterations() - 1});
  EXPECT_EQ(SolveProblem(limited, p), QpStatus::kMaxIterations);
  EXPECT_EQ(limited.status(), QpStatus::kMaxIterations);
}

TEST(DenseQpSolverTest, WarmStartFromTheOptimalActiveSetNeedsNoIterations) {
  std::mt19937 rng(47);
  const QpProblem p = MakeForceDistributionQp(4, false, rng);
  DenseQpSolver solver(12, 0, 24);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  ASSERT_GT(solver.iterations(), 0);
  const Eigen::VectorXd x = solver.x();
  const std::vector<int> active(solver.active_set().begin(), solver.active_set().end());
  ASSERT_EQ(solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in, active), QpStatus::kOk);
  EXPECT_EQ(solver.iterations(), 0);
  EXPECT_LE((solver.x() - x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.norm()));
}

TEST(DenseQpSolverTest, WarmStartFromARandomGuessGivesTheColdSolution) {
  std::mt19937 rng(53);
  DenseQpSolver cold(12, 6, 24);
  DenseQpSolver warm(12, 6, 24);
  for (int trial = 0; trial < 100; ++trial) {
    SCOPED_TRACE(trial);
    const Sizes s = RandomSizes(rng);
    const QpProblem p = MakeRandomFeasibleQp(s.n, s.m_eq, s.m_in, rng);
    std::vector<int> guess;
    std::bernoulli_distribution pick(0.4);
    for (int i = 0; i < s.m_in; ++i) {
      if (pick(rng)) guess.push_back(i);
    }
    if (!guess.empty() && static_cast<int>(guess.size()) < s.m_in) {
      guess.push_back(guess.front());  // a repeat is skipped
    }
    ASSERT_EQ(SolveProblem(cold, p), QpStatus::kOk);
    ASSERT_EQ(warm.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in, guess), QpStatus::kOk);
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + cold.x().norm()));
    ExpectKkt(warm, p);
  }
}

TEST(DenseQpSolverTest, WarmStartFromItsOwnActiveSetAfterAPerturbation) {
  std::mt19937 rng(59);
  QpProblem p = MakeForceDistributionQp(4, false, rng);
  DenseQpSolver solver(12, 0, 24);
  DenseQpSolver cold(12, 0, 24);
  ASSERT_EQ(SolveProblem(solver, p), QpStatus::kOk);
  p.g += 5.0 * testing::RandomNormal(12, 1, rng);  // the next control cycle's problem
  ASSERT_EQ(solver.Solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in, solver.active_set()),
            QpStatus::kOk);
  ASSERT_EQ(SolveProblem(cold, p), QpStatus::kOk);
  EXPECT_LE((solver.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + cold.x().norm()));
}

TEST(DenseQpSolverTest, SmallerProblemsReuseALargerSolver) {
  std::mt19937 rng(61);
  DenseQpSolver shared(12, 6, 24);
  for (int legs : {4, 3, 2, 4}) {
    SCOPED_TRACE(legs);
    const QpProblem p = MakeForceDistributionQp(legs, legs == 3, rng);
    DenseQpSolver fresh(3 * legs, 6, 6 * legs);
    ASSERT_EQ(SolveProblem(shared, p), QpStatus::kOk);
    ASSERT_EQ(SolveProblem(fresh, p), QpStatus::kOk);
    EXPECT_EQ(shared.x().size(), 3 * legs);
    EXPECT_LE((shared.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + fresh.x().norm()));
  }
}

TEST(DenseQpSolverTest, ConstructorRejectsBadSizesWithTheValue) {
  try {
    DenseQpSolver solver(0, 0, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DenseQpSolver: max_variables is 0, must be > 0");
  }
  try {
    DenseQpSolver solver(3, 0, -2);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DenseQpSolver: max_inequalities is -2, must be >= 0");
  }
}

TEST(DenseQpSolverTest, ConstructorRejectsBadSettingsWithTheValue) {
  try {
    DenseQpSolver solver(3, 0, 0, QpSettings{.max_iterations = 0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DenseQpSolver: settings.max_iterations is 0, must be > 0");
  }
}

TEST(DenseQpSolverDeathTest, MismatchedSizesAbortWithTheSizes) {
  DenseQpSolver solver(4, 0, 2);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(2);
  const Eigen::MatrixXd A_eq(0, 3);
  const Eigen::VectorXd b_eq(0);
  const Eigen::MatrixXd A_in = Eigen::MatrixXd::Zero(2, 3);
  const Eigen::VectorXd b_in = Eigen::VectorXd::Zero(2);
  EXPECT_DEATH(solver.Solve(H, g, A_eq, b_eq, A_in, b_in), "g.size\\(\\) is 2, expected 3");
}

TEST(DenseQpSolverDeathTest, ProblemsBeyondTheCapacityAbort) {
  DenseQpSolver solver(2, 0, 0);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(3);
  const Eigen::MatrixXd A(0, 3);
  const Eigen::VectorXd b(0);
  EXPECT_DEATH(solver.Solve(H, g, A, b, A, b),
               "the number of variables is 3, the solver was built for at most 2");
}

TEST(DenseQpSolverTest, StatusNames) {
  EXPECT_EQ(ToString(QpStatus::kOk), "ok");
  EXPECT_EQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_EQ(ToString(QpStatus::kMaxIterations), "max iterations");
  EXPECT_EQ(ToString(QpStatus::kNotPositiveDefinite), "not positive definite");
  EXPECT_EQ(ToString(QpStatus::kNonFiniteInput), "non-finite input");
  EXPECT_EQ(ToString(QpStatus::kNumericalFailure), "numerical failure");
}

}  // namespace
}  // namespace surefoot::wbc
