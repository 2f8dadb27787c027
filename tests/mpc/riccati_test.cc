// The Riccati recursion against a dense KKT solve of the same equality-constrained LQ problem.

#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mpc/sqp/riccati.h"

namespace surefoot::mpc {
namespace {

template <int Nx, int Nu>
struct RandomLq {
  std::vector<LqStage<Nx, Nu>> stages;
  LqTerminal<Nx> terminal;
  Eigen::Matrix<double, Nx, 1> dx0;
};

template <int Nx, int Nu>
RandomLq<Nx, Nu> MakeRandomLq(int num_stages, unsigned seed, const std::vector<int>& nc) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto randn = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = n01(rng);
    return m;
  };
  RandomLq<Nx, Nu> lq;
  lq.stages.resize(static_cast<std::size_t>(num_stages));
  for (int k = 0; k < num_stages; ++k) {
    LqStage<Nx, Nu>& s = lq.stages[static_cast<std::size_t>(k)];
    s.A = Eigen::Matrix<double, Nx, Nx>::Identity() + 0.3 * randn(Nx, Nx);
    s.B = randn(Nx, Nu);
    s.b = randn(Nx, 1);
    const Eigen::MatrixXd M = randn(Nx + Nu, Nx + Nu);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(Nx + Nu, Nx + Nu);
    s.Q = H.topLeftCorner(Nx, Nx);
    s.S = H.bottomLeftCorner(Nu, Nx);
    s.R = H.bottomRightCorner(Nu, Nu);
    s.q = randn(Nx, 1);
    s.r = randn(Nu, 1);
    s.nc = nc[static_cast<std::size_t>(k) % nc.size()];
    s.C.topRows(s.nc) = randn(s.nc, Nx);
    s.D.topRows(s.nc) = randn(s.nc, Nu);
    s.e.head(s.nc) = randn(s.nc, 1);
  }
  const Eigen::MatrixXd M = randn(Nx, Nx);
  lq.terminal.Q = M * M.transpose();
  lq.terminal.q = randn(Nx, 1);
  lq.dx0 = randn(Nx, 1);
  return lq;
}

// The same problem as one dense KKT system over w = (dx_0..dx_N, du_0..du_{N-1}).
template <int Nx, int Nu>
Eigen::VectorXd SolveDenseKkt(const RandomLq<Nx, Nu>& lq) {
  const int N = static_cast<int>(lq.stages.size());
  const int nw = (N + 1) * Nx + N * Nu;
  int ne = (N + 1) * Nx;
  for (const auto& s : lq.stages) ne += s.nc;
  const auto ix = [&](int k) { return k * Nx; };
  const auto iu = [&](int k) { return (N + 1) * Nx + k * Nu; };
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nw, nw);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(nw);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(ne, nw);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(ne);
  int row = 0;
  A.block(row, ix(0), Nx, Nx).setIdentity();
  c.segment(row, Nx) = lq.dx0;
  row += Nx;
  for (int k = 0; k < N; ++k) {
    const auto& s = lq.stages[static_cast<std::size_t>(k)];
    H.block(ix(k), ix(k), Nx, Nx) = s.Q;
    H.block(iu(k), ix(k), Nu, Nx) = s.S;
    H.block(ix(k), iu(k), Nx, Nu) = s.S.transpose();
    H.block(iu(k), iu(k), Nu, Nu) = s.R;
    g.segment(ix(k), Nx) = s.q;
    g.segment(iu(k), Nu) = s.r;
    // dx_{k+1} - A dx_k - B du_k = b
    A.block(row, ix(k + 1), Nx, Nx).setIdentity();
    A.block(row, ix(k), Nx, Nx) = -s.A;
    A.block(row, iu(k), Nx, Nu) = -s.B;
    c.segment(row, Nx) = s.b;
    row += Nx;
    // C dx + D du = -e
    A.block(row, ix(k), s.nc, Nx) = s.C.topRows(s.nc);
    A.block(row, iu(k), s.nc, Nu) = s.D.topRows(s.nc);
    c.segment(row, s.nc) = -s.e.head(s.nc);
    row += s.nc;
  }
  H.block(ix(N), ix(N), Nx, Nx) = lq.terminal.Q;
  g.segment(ix(N), Nx) = lq.terminal.q;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nw + ne, nw + ne);
  K.topLeftCorner(nw, nw) = H;
  K.topRightCorner(nw, ne) = A.transpose();
  K.bottomLeftCorner(ne, nw) = A;
  Eigen::VectorXd rhs(nw + ne);
  rhs << -g, c;
  return K.fullPivLu().solve(rhs).head(nw);
}

template <int Nx, int Nu>
double MaxDifferenceToKkt(const RandomLq<Nx, Nu>& lq) {
  const int N = static_cast<int>(lq.stages.size());
  RiccatiSolver<Nx, Nu> solver(N);
  std::vector<Eigen::Matrix<double, Nx, 1>> dx(static_cast<std::size_t>(N + 1));
  std::vector<Eigen::Matrix<double, Nu, 1>> du(static_cast<std::size_t>(N));
  EXPECT_EQ(solver.Solve(lq.stages.data(), lq.terminal, lq.dx0, dx.data(), du.data()), LqStatus::kOk);
  const Eigen::VectorXd w = SolveDenseKkt(lq);
  double diff = 0.0;
  for (int k = 0; k <= N; ++k) {
    diff = std::max(diff, (dx[static_cast<std::size_t>(k)] - w.segment(k * Nx, Nx)).cwiseAbs().maxCoeff());
  }
  for (int k = 0; k < N; ++k) {
    diff = std::max(diff, (du[static_cast<std::size_t>(k)] - w.segment((N + 1) * Nx + k * Nu, Nu))
                              .cwiseAbs().maxCoeff());
  }
  return diff;
}

TEST(RiccatiTest, UnconstrainedMatchesDenseKkt) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    EXPECT_LT(MaxDifferenceToKkt(MakeRandomLq<4, 3>(8, seed, {0})), 1e-8) << "seed " << seed;
  }
}

TEST(RiccatiTest, ProjectedEqualityConstraintsMatchDenseKkt) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    EXPECT_LT(MaxDifferenceToKkt(MakeRandomLq<4, 3>(8, seed, {1, 0, 2, 3})), 1e-8) << "seed " << seed;
  }
}

TEST(RiccatiTest, FullSizeStagesWithConstraintsMatchDenseKkt) {
  EXPECT_LT(MaxDifferenceToKkt(MakeRandomLq<24, 24>(4, 11, {13, 12, 0, 16})), 1e-8);
}

TEST(RiccatiTest, ReportsDependentConstraintRows) {
  RandomLq<4, 3> lq = MakeRandomLq<4, 3>(3, 2, {2});
  lq.stages[1].D.row(1) = 2.0 * lq.stages[1].D.row(0);
  RiccatiSolver<4, 3> solver(3);
  std::vector<Eigen::Matrix<double, 4, 1>> dx(4);
  std::vector<Eigen::Matrix<double, 3, 1>> du(3);
  EXPECT_EQ(solver.Solve(lq.stages.data(), lq.terminal, lq.dx0, dx.data(), du.data()),
            LqStatus::kRankDeficientConstraints);
}

TEST(RiccatiTest, ReportsANonConvexInputHessian) {
  RandomLq<4, 3> lq = MakeRandomLq<4, 3>(3, 3, {0});
  lq.stages[2].R = -Eigen::Matrix3d::Identity();
  lq.stages[2].S.setZero();
  lq.terminal.Q.setZero();
  RiccatiSolver<4, 3> solver(3);
  std::vector<Eigen::Matrix<double, 4, 1>> dx(4);
  std::vector<Eigen::Matrix<double, 3, 1>> du(3);
  EXPECT_EQ(solver.Solve(lq.stages.data(), lq.terminal, lq.dx0, dx.data(), du.data()),
            LqStatus::kNotPositiveDefinite);
}

}  // namespace
}  // namespace surefoot::mpc
