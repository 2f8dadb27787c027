#pragma once
// Seeded random QPs for the solver tests (and bench/bench_qp): generic feasible problems and the
// WBC's force-distribution shape, plus the KKT residuals of a claimed solution.

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace surefoot::wbc::testing {

// minimize 1/2 x^T H x + g^T x  s.t.  A_eq x = b_eq,  A_in x >= b_in.
struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A_eq;
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd A_in;
  Eigen::VectorXd b_in;
};

inline Eigen::MatrixXd RandomNormal(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&]() { return normal(rng); });
}

// H = M M^T / n + 0.1 I; the constraints hold at a random point x0 (a fraction of the inequalities
// with equality there), and g pulls the unconstrained minimum away so that some end up active.
inline QpProblem MakeRandomFeasibleQp(int n, int m_eq, int m_in, std::mt19937& rng) {
  QpProblem p;
  const Eigen::MatrixXd M = RandomNormal(n, n, rng);
  p.H = M * M.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = 10.0 * RandomNormal(n, 1, rng);
  const Eigen::VectorXd x0 = RandomNormal(n, 1, rng);
  p.A_eq = RandomNormal(m_eq, n, rng);
  p.b_eq = p.A_eq * x0;
  p.A_in = RandomNormal(m_in, n, rng);
  std::bernoulli_distribution tight(0.3);
  std::uniform_real_distribution<double> slack(0.0, 2.0);
  p.b_in = p.A_in * x0;
  for (int i = 0; i < m_in; ++i) {
    if (!tight(rng)) p.b_in[i] -= slack(rng);
  }
  return p;
}

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// The force-distribution QP of the WBC over `legs` stance feet (forces stacked per leg, in W):
// friction pyramid (mu 0.5) about a tilted surface normal and normal force in [5, 400] N, 6 rows
// per leg. With `wrench_equality` the CoM wrench is an equality (G f = w) and the cost pulls f to
// the reference forces; otherwise the cost is |G f - w|^2 + 1e-3 |f - f_ref|^2. The wrench is made
// by a force inside every cone, so the equality form is feasible.
inline QpProblem MakeForceDistributionQp(int legs, bool wrench_equality, std::mt19937& rng) {
  constexpr double kMu = 0.5;
  constexpr double kMinNormal = 5.0;
  constexpr double kMaxNormal = 400.0;
  constexpr double kMass = 21.5;
  const int n = 3 * legs;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> normal_force(20.0, 150.0);
  const double x_sign[4] = {1.0, 1.0, -1.0, -1.0};
  const double y_sign[4] = {-1.0, 1.0, -1.0, 1.0};
  Eigen::MatrixXd G(6, n);
  Eigen::VectorXd f_feasible(n);
  Eigen::VectorXd f_ref = Eigen::VectorXd::Zero(n);
  QpProblem p;
  p.A_in.setZero(6 * legs, n);
  p.b_in.setZero(6 * legs);
  for (int leg = 0; leg < legs; ++leg) {
    const Eigen::Vector3d p_CF(0.24 * x_sign[leg] + 0.05 * unit(rng),
                               0.13 * y_sign[leg] + 0.05 * unit(rng), -0.40 + 0.05 * unit(rng));
    const Eigen::Vector3d normal =
        Eigen::Vector3d(0.3 * unit(rng), 0.3 * unit(rng), 1.0).normalized();
    const Eigen::Vector3d t1 = normal.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d t2 = normal.cross(t1);
    G.block(0, 3 * leg, 3, 3).setIdentity();
    G.block(3, 3 * leg, 3, 3) = Skew(p_CF);
    const int r = 6 * leg;
    p.A_in.block(r + 0, 3 * leg, 1, 3) = normal.transpose();
    p.b_in[r + 0] = kMinNormal;
    p.A_in.block(r + 1, 3 * leg, 1, 3) = -normal.transpose();
    p.b_in[r + 1] = -kMaxNormal;
    p.A_in.block(r + 2, 3 * leg, 1, 3) = (kMu * normal - t1).transpose();
    p.A_in.block(r + 3, 3 * leg, 1, 3) = (kMu * normal + t1).transpose();
    p.A_in.block(r + 4, 3 * leg, 1, 3) = (kMu * normal - t2).transpose();
    p.A_in.block(r + 5, 3 * leg, 1, 3) = (kMu * normal + t2).transpose();
    const double fn = normal_force(rng);
    f_feasible.segment<3>(3 * leg) = fn * (normal + 0.5 * kMu * (unit(rng) * t1 + unit(rng) * t2));
    f_ref[3 * leg + 2] = kMass * 9.81 / legs;
  }
  const Eigen::VectorXd w = G * f_feasible;
  if (wrench_equality) {
    p.H = Eigen::MatrixXd::Identity(n, n);
    p.g = -f_ref;
    p.A_eq = G;
    p.b_eq = w;
  } else {
    constexpr double kBias = 1e-3;
    Eigen::VectorXd w_desired = w;
    // Large enough that some friction and normal-force bounds bind.
    w_desired.head<3>() += 80.0 * RandomNormal(3, 1, rng);
    w_desired.tail<3>() += 20.0 * RandomNormal(3, 1, rng);
    p.H = G.transpose() * G + kBias * Eigen::MatrixXd::Identity(n, n);
    p.g = -G.transpose() * w_desired - kBias * f_ref;
    p.A_eq.setZero(0, n);
    p.b_eq.setZero(0);
  }
  return p;
}

struct KktResiduals {
  double stationarity = 0.0;        // |H x + g - A_eq^T y - A_in^T lambda|_inf
  double equality = 0.0;            // |A_eq x - b_eq|_inf
  double inequality = 0.0;          // max(0, max_i b_in_i - A_in_i x)
  double min_multiplier = 0.0;      // min_i lambda_i (0 when there are none)
  double complementarity = 0.0;     // max_i |lambda_i (A_in_i x - b_in_i)|
};

inline KktResiduals CalcKktResiduals(const QpProblem& p, const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& y_eq, const Eigen::VectorXd& lambda) {
  KktResiduals k;
  Eigen::VectorXd grad = p.H * x + p.g;
  if (p.A_eq.rows() > 0) grad -= p.A_eq.transpose() * y_eq;
  if (p.A_in.rows() > 0) grad -= p.A_in.transpose() * lambda;
  k.stationarity = grad.lpNorm<Eigen::Infinity>();
  if (p.A_eq.rows() > 0) k.equality = (p.A_eq * x - p.b_eq).lpNorm<Eigen::Infinity>();
  if (p.A_in.rows() > 0) {
    const Eigen::VectorXd slack = p.A_in * x - p.b_in;
    k.inequality = std::max(0.0, -slack.minCoeff());
    k.min_multiplier = lambda.minCoeff();
    k.complementarity = lambda.cwiseProduct(slack).lpNorm<Eigen::Infinity>();
  }
  return k;
}

}  // namespace surefoot::wbc::testing
