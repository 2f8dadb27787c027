#include "wbc/qp/dense_qp_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace surefoot::wbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A pivot of the Cholesky factor below this fraction of H's largest diagonal entry means H is
// singular or indefinite at double precision.
constexpr double kPivotTolerance = 1e-12;
// A new constraint normal whose component outside the span of the active normals (|d2| in the
// J-metric) is below this fraction of its whole length is taken as linearly dependent.
constexpr double kDependenceTolerance = 1e-10;

[[noreturn]] void AbortOnSize(const char* what, Eigen::Index value, Eigen::Index expected) {
  std::fprintf(stderr, "DenseQpSolver::Solve: %s is %ld, expected %ld\n", what,
               static_cast<long>(value), static_cast<long>(expected));
  std::abort();
}

[[noreturn]] void AbortOnCapacity(const char* what, Eigen::Index value, Eigen::Index capacity) {
  std::fprintf(stderr, "DenseQpSolver::Solve: %s is %ld, the solver was built for at most %ld\n",
               what, static_cast<long>(value), static_cast<long>(capacity));
  std::abort();
}

}  // namespace

std::string_view ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOk: return "ok";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kMaxIterations: return "max iterations";
    case QpStatus::kNotPositiveDefinite: return "not positive definite";
    case QpStatus::kNonFiniteInput: return "non-finite input";
    case QpStatus::kNumericalFailure: return "numerical failure";
  }
  return "unknown";
}

DenseQpSolver::DenseQpSolver(int max_variables, int max_equalities, int max_inequalities,
                             const QpSettings& settings)
    : settings_(settings),
      capacity_n_(max_variables),
      capacity_eq_(max_equalities),
      capacity_in_(max_inequalities) {
  if (max_variables <= 0) {
    throw std::invalid_argument("DenseQpSolver: max_variables is " + std::to_string(max_variables) +
                                ", must be > 0");
  }
  if (max_equalities < 0) {
    throw std::invalid_argument("DenseQpSolver: max_equalities is " +
                                std::to_string(max_equalities) + ", must be >= 0");
  }
  if (max_inequalities < 0) {
    throw std::invalid_argument("DenseQpSolver: max_inequalities is " +
                                std::to_string(max_inequalities) + ", must be >= 0");
  }
  if (settings.max_iterations <= 0) {
    throw std::invalid_argument("DenseQpSolver: settings.max_iterations is " +
                                std::to_string(settings.max_iterations) + ", must be > 0");
  }
  if (!(settings.feasibility_tolerance > 0.0) || !std::isfinite(settings.feasibility_tolerance)) {
    throw std::invalid_argument("DenseQpSolver: settings.feasibility_tolerance is " +
                                std::to_string(settings.feasibility_tolerance) +
                                ", must be finite and > 0");
  }
  const Index n = capacity_n_;
  L_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  active_.setZero(n);
  u_.setZero(n);
  in_active_.setConstant(capacity_in_, false);
  eq_skipped_.setConstant(capacity_eq_, false);
  x_.setZero(n);
  np_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  work_.setZero(n);
  slack_.setZero(capacity_in_);
  row_norm_in_.setZero(capacity_in_);
  guess_.setZero(capacity_in_);
  y_eq_.setZero(capacity_eq_);
  lambda_in_.setZero(capacity_in_);
  active_out_.setZero(n);
}

QpStatus DenseQpSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                              const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                              const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                              const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                              const Eigen::Ref<const Eigen::VectorXd>& b_in) {
  return Solve(H, g, A_eq, b_eq, A_in, b_in, {});
}

QpStatus DenseQpSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                              const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                              const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                              const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                              const Eigen::Ref<const Eigen::VectorXd>& b_in,
                              std::span<const int> initial_active_set) {
  const Index n = H.rows();
  if (n <= 0) AbortOnSize("H.rows()", n, 1);
  if (n > capacity_n_) AbortOnCapacity("the number of variables", n, capacity_n_);
  if (H.cols() != n) AbortOnSize("H.cols()", H.cols(), n);
  if (g.size() != n) AbortOnSize("g.size()", g.size(), n);
  if (A_eq.rows() > capacity_eq_) AbortOnCapacity("A_eq.rows()", A_eq.rows(), capacity_eq_);
  if (A_eq.rows() > 0 && A_eq.cols() != n) AbortOnSize("A_eq.cols()", A_eq.cols(), n);
  if (b_eq.size() != A_eq.rows()) AbortOnSize("b_eq.size()", b_eq.size(), A_eq.rows());
  if (A_in.rows() > capacity_in_) AbortOnCapacity("A_in.rows()", A_in.rows(), capacity_in_);
  if (A_in.rows() > 0 && A_in.cols() != n) AbortOnSize("A_in.cols()", A_in.cols(), n);
  if (b_in.size() != A_in.rows()) AbortOnSize("b_in.size()", b_in.size(), A_in.rows());
  const auto num_guess = static_cast<Index>(initial_active_set.size());
  if (num_guess > A_in.rows()) {
    AbortOnCapacity("initial_active_set.size()", num_guess, A_in.rows());
  }
  // Copy first: the guess may be this solver's own active_set().
  for (Index k = 0; k < num_guess; ++k) {
    const int i = initial_active_set[static_cast<std::size_t>(k)];
    if (i < 0 || i >= A_in.rows()) {
      AbortOnCapacity("an initial_active_set index", i, A_in.rows() - 1);
    }
    guess_[k] = i;
  }
  n_ = n;
  m_eq_ = A_eq.rows();
  m_in_ = A_in.rows();
  status_ = SolveImpl(H, g, A_eq, b_eq, A_in, b_in, num_guess);
  return status_;
}

QpStatus DenseQpSolver::SolveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                  const Eigen::Ref<const Eigen::VectorXd>& g,
                                  const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                                  const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                                  const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                                  const Eigen::Ref<const Eigen::VectorXd>& b_in, Index num_guess) {
  const Index n = n_;
  iterations_ = 0;
  q_ = 0;
  objective_ = 0.0;
  num_active_out_ = 0;
  x_.head(n).setZero();
  y_eq_.head(m_eq_).setZero();
  lambda_in_.head(m_in_).setZero();
  in_active_.head(m_in_).setConstant(false);
  eq_skipped_.head(m_eq_).setConstant(false);

  if (!H.allFinite() || !g.allFinite() || !A_eq.allFinite() || !b_eq.allFinite() ||
      !A_in.allFinite() || !b_in.allFinite()) {
    return QpStatus::kNonFiniteInput;
  }
  if (!FactorHessian(H)) return QpStatus::kNotPositiveDefinite;
  for (Index i = 0; i < m_in_; ++i) row_norm_in_[i] = A_in.row(i).norm();

  // The starting S-pair: the optimum with every equality and every guessed inequality imposed as an
  // equality, then with the guessed ones whose multiplier is negative dropped.
  for (Index i = 0; i < m_eq_; ++i) {
    LoadNormal(A_eq, A_in, static_cast<int>(i));
    if (CalcStepData()) {
      eq_skipped_[i] = true;
    } else {
      AddToActiveSet(static_cast<int>(i));
    }
  }
  for (Index k = 0; k < num_guess; ++k) {
    const int i = guess_[k];
    if (in_active_[i]) continue;
    LoadNormal(A_eq, A_in, static_cast<int>(m_eq_) + i);
    if (!CalcStepData()) AddToActiveSet(static_cast<int>(m_eq_) + i);
  }
  CalcActiveSetOptimum(g, b_eq, b_in);
  for (Index i = 0; i < m_eq_; ++i) {
    if (!eq_skipped_[i]) continue;
    // A redundant equality is a combination of the active ones: consistent or infeasible.
    const double residual = A_eq.row(i).dot(x_.head(n)) - b_eq[i];
    if (std::abs(residual) > Tolerance(b_eq[i], A_eq.row(i).norm(), x_.head(n).norm())) {
      Finish(g);
      return QpStatus::kInfeasible;
    }
  }
  while (true) {
    Index most_negative = -1;
    for (Index k = 0; k < q_; ++k) {
      if (active_[k] >= m_eq_ && u_[k] < 0.0 &&
          (most_negative < 0 || u_[k] < u_[most_negative])) {
        most_negative = k;
      }
    }
    if (most_negative < 0) break;
    if (iterations_ >= settings_.max_iterations) {
      Finish(g);
      return QpStatus::kMaxIterations;
    }
    DropFromActiveSet(most_negative);
    ++iterations_;
    CalcActiveSetOptimum(g, b_eq, b_in);
  }

  // The dual iteration: add the most violated inequality, taking partial steps (dropping blocking
  // constraints) until it is satisfied with equality and joins the active set.
  while (true) {
    if (!x_.head(n).allFinite()) {
      Finish(g);
      return QpStatus::kNumericalFailure;
    }
    slack_.head(m_in_).noalias() = A_in * x_.head(n);
    slack_.head(m_in_) -= b_in;
    const double x_norm = x_.head(n).norm();
    Index p = -1;
    double worst = 0.0;
    for (Index i = 0; i < m_in_; ++i) {
      if (in_active_[i]) continue;
      const double s = slack_[i];
      if (s >= -Tolerance(b_in[i], row_norm_in_[i], x_norm)) continue;
      // Distance to the constraint's plane; a zero row that is violated can never be satisfied.
      const double violation = row_norm_in_[i] > 0.0 ? s / row_norm_in_[i] : -kInf;
      if (p < 0 || violation < worst) {
        p = i;
        worst = violation;
      }
    }
    if (p < 0) break;

    const int constraint = static_cast<int>(m_eq_ + p);
    LoadNormal(A_eq, A_in, constraint);
    double s_p = slack_[p];
    double u_plus = 0.0;
    while (true) {
      if (iterations_ >= settings_.max_iterations) {
        Finish(g);
        return QpStatus::kMaxIterations;
      }
      ++iterations_;
      const bool dependent = CalcStepData();
      // Partial step: the largest dual step that keeps the active inequalities' multipliers >= 0.
      double t1 = kInf;
      Index blocking = -1;
      for (Index k = 0; k < q_; ++k) {
        if (active_[k] >= m_eq_ && r_[k] > 0.0) {
          const double ratio = u_[k] / r_[k];
          if (ratio < t1) {
            t1 = ratio;
            blocking = k;
          }
        }
      }
      // Full step: the primal step that satisfies constraint p with equality (z^T np = |d2|^2).
      const double t2 = dependent ? kInf : -s_p / d2_norm_sq_;
      if (t1 == kInf && t2 == kInf) {
        Finish(g);
        return QpStatus::kInfeasible;
      }
      if (t2 == kInf) {
        // No primal direction: a pure dual step, then the blocking constraint leaves.
        u_.head(q_) -= t1 * r_.head(q_);
        u_plus += t1;
        DropFromActiveSet(blocking);
        continue;
      }
      const double t = std::min(t1, t2);
      x_.head(n) += t * z_.head(n);
      u_.head(q_) -= t * r_.head(q_);
      u_plus += t;
      if (t2 <= t1) {
        AddToActiveSet(constraint);
        u_[q_ - 1] = u_plus;
        break;
      }
      DropFromActiveSet(blocking);
      s_p = np_.head(n).dot(x_.head(n)) - b_in[p];
    }
  }
  Finish(g);
  return QpStatus::kOk;
}

bool DenseQpSolver::FactorHessian(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  const Index n = n_;
  double max_diagonal = 0.0;
  for (Index j = 0; j < n; ++j) max_diagonal = std::max(max_diagonal, H(j, j));
  if (!(max_diagonal > 0.0)) return false;
  const double min_pivot = kPivotTolerance * max_diagonal;
  // Cholesky H = L L^T from the lower triangle, column by column.
  for (Index j = 0; j < n; ++j) {
    double pivot = H(j, j);
    for (Index k = 0; k < j; ++k) pivot -= L_(j, k) * L_(j, k);
    if (!(pivot > min_pivot)) return false;
    const double l_jj = std::sqrt(pivot);
    L_(j, j) = l_jj;
    for (Index i = j + 1; i < n; ++i) {
      double sum = H(i, j);
      for (Index k = 0; k < j; ++k) sum -= L_(i, k) * L_(j, k);
      L_(i, j) = sum / l_jj;
    }
  }
  // J = L^-T (upper triangular): row c of J is column c of L^-1, by forward substitution.
  J_.topLeftCorner(n, n).setZero();
  for (Index c = 0; c < n; ++c) {
    J_(c, c) = 1.0 / L_(c, c);
    for (Index i = c + 1; i < n; ++i) {
      double sum = 0.0;
      for (Index k = c; k < i; ++k) sum += L_(i, k) * J_(c, k);
      J_(c, i) = -sum / L_(i, i);
    }
  }
  return true;
}

void DenseQpSolver::LoadNormal(const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                               const Eigen::Ref<const Eigen::MatrixXd>& A_in, int constraint) {
  if (constraint < m_eq_) {
    np_.head(n_) = A_eq.row(constraint).transpose();
  } else {
    np_.head(n_) = A_in.row(constraint - m_eq_).transpose();
  }
}

bool DenseQpSolver::CalcStepData() {
  const Index n = n_;
  const Index q = q_;
  d_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * np_.head(n);
  d2_norm_sq_ = d_.segment(q, n - q).squaredNorm();
  const bool dependent =
      !(d2_norm_sq_ > kDependenceTolerance * kDependenceTolerance * d_.head(n).squaredNorm());
  if (dependent) {
    z_.head(n).setZero();
  } else {
    z_.head(n).noalias() = J_.block(0, q, n, n - q) * d_.segment(q, n - q);
  }
  // r = R^-1 d1 by back substitution.
  for (Index k = q - 1; k >= 0; --k) {
    double sum = d_[k];
    for (Index j = k + 1; j < q; ++j) sum -= R_(k, j) * r_[j];
    r_[k] = sum / R_(k, k);
  }
  return dependent;
}

void DenseQpSolver::AddToActiveSet(int constraint) {
  const Index n = n_;
  const Index q = q_;
  // Givens rotations from the bottom zero d2 below its first entry; J's columns turn alike so that
  // J^T np stays equal to d.
  for (Index j = n - 1; j > q; --j) {
    const double a = d_[j - 1];
    const double b = d_[j];
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    d_[j - 1] = h;
    d_[j] = 0.0;
    for (Index row = 0; row < n; ++row) {
      const double t1 = J_(row, j - 1);
      const double t2 = J_(row, j);
      J_(row, j - 1) = c * t1 + s * t2;
      J_(row, j) = -s * t1 + c * t2;
    }
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  active_[q] = constraint;
  u_[q] = 0.0;
  if (constraint >= m_eq_) in_active_[constraint - m_eq_] = true;
  ++q_;
}

void DenseQpSolver::DropFromActiveSet(Index position) {
  const Index n = n_;
  const int constraint = active_[position];
  if (constraint >= m_eq_) in_active_[constraint - m_eq_] = false;
  for (Index k = position; k + 1 < q_; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    active_[k] = active_[k + 1];
    u_[k] = u_[k + 1];
  }
  --q_;
  // The shifted columns leave R upper Hessenberg from `position` on; rotations of adjacent rows
  // restore the triangle, and the same rotations of J's columns keep J^T N = [R; 0].
  for (Index k = position; k < q_; ++k) {
    const double a = R_(k, k);
    const double b = R_(k + 1, k);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    R_(k, k) = h;
    R_(k + 1, k) = 0.0;
    for (Index col = k + 1; col < q_; ++col) {
      const double t1 = R_(k, col);
      const double t2 = R_(k + 1, col);
      R_(k, col) = c * t1 + s * t2;
      R_(k + 1, col) = -s * t1 + c * t2;
    }
    for (Index row = 0; row < n; ++row) {
      const double t1 = J_(row, k);
      const double t2 = J_(row, k + 1);
      J_(row, k) = c * t1 + s * t2;
      J_(row, k + 1) = -s * t1 + c * t2;
    }
  }
}

void DenseQpSolver::CalcActiveSetOptimum(const Eigen::Ref<const Eigen::VectorXd>& g,
                                         const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                                         const Eigen::Ref<const Eigen::VectorXd>& b_in) {
  // With J = [J1 J2] split after the q active columns, the optimum on {N^T x = b_A} is
  // x = J1 R^-T b_A - J2 J2^T g, with multipliers u = R^-1 (R^-T b_A + J1^T g).
  const Index n = n_;
  const Index q = q_;
  for (Index k = 0; k < q; ++k) {  // r := R^-T b_A by forward substitution
    const int c = active_[k];
    double sum = c < m_eq_ ? b_eq[c] : b_in[c - m_eq_];
    for (Index j = 0; j < k; ++j) sum -= R_(j, k) * r_[j];
    r_[k] = sum / R_(k, k);
  }
  work_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * g;
  x_.head(n).noalias() = J_.topLeftCorner(n, q) * r_.head(q);
  x_.head(n).noalias() -= J_.block(0, q, n, n - q) * work_.segment(q, n - q);
  for (Index k = q - 1; k >= 0; --k) {  // u := R^-1 (r + J1^T g) by back substitution
    double sum = r_[k] + work_[k];
    for (Index j = k + 1; j < q; ++j) sum -= R_(k, j) * u_[j];
    u_[k] = sum / R_(k, k);
  }
}

double DenseQpSolver::Tolerance(double b, double row_norm, double x_norm) const {
  return settings_.feasibility_tolerance * (1.0 + std::abs(b) + row_norm * x_norm);
}

void DenseQpSolver::Finish(const Eigen::Ref<const Eigen::VectorXd>& g) {
  const Index n = n_;
  y_eq_.head(m_eq_).setZero();
  lambda_in_.head(m_in_).setZero();
  num_active_out_ = 0;
  for (Index k = 0; k < q_; ++k) {
    const int c = active_[k];
    if (c < m_eq_) {
      y_eq_[c] = u_[k];
    } else {
      lambda_in_[c - m_eq_] = u_[k];
      active_out_[num_active_out_++] = static_cast<int>(c - m_eq_);
    }
  }
  // 1/2 x^T H x = 1/2 |L^T x|^2.
  double half_quadratic = 0.0;
  for (Index i = 0; i < n; ++i) {
    double sum = 0.0;
    for (Index k = i; k < n; ++k) sum += L_(k, i) * x_[k];
    half_quadratic += 0.5 * sum * sum;
  }
  objective_ = half_quadratic + g.dot(x_.head(n));
}

}  // namespace surefoot::wbc
