#pragma once
/// @file
/// The equality-constrained LQ subproblem of the multiple-shooting SQP, solved by a Riccati
/// recursion (linear in the number of stages, no dense KKT):
///
///   min  sum_k [ 1/2 dx_k' Q_k dx_k + du_k' S_k dx_k + 1/2 du_k' R_k du_k + q_k' dx_k + r_k' du_k ]
///        + 1/2 dx_N' Q_N dx_N + q_N' dx_N
///   s.t. dx_0 given,  dx_{k+1} = A_k dx_k + B_k du_k + b_k,  C_k dx_k + D_k du_k + e_k = 0.
///
/// The stage equalities are eliminated by projection (OCS2's choice): with D_k' = [Q1 Q2] [R1; 0]
/// (Householder QR), du = P dx + p0 + Q2 z, P = -Q1 R1^-T C, p0 = -Q1 R1^-T e, and the recursion
/// runs over the free directions z. Preconditions: D_k has full row rank (checked), the
/// projected input Hessian is positive definite (checked), nc_k <= Nu.
///
/// Fixed-size (or fixed-capacity) Eigen types throughout: Solve allocates nothing.

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

namespace surefoot::mpc {

template <int Nx, int Nu>
struct LqStage {
  Eigen::Matrix<double, Nx, Nx> A = Eigen::Matrix<double, Nx, Nx>::Zero();
  Eigen::Matrix<double, Nx, Nu> B = Eigen::Matrix<double, Nx, Nu>::Zero();
  Eigen::Matrix<double, Nx, 1> b = Eigen::Matrix<double, Nx, 1>::Zero();
  Eigen::Matrix<double, Nx, Nx> Q = Eigen::Matrix<double, Nx, Nx>::Zero();
  Eigen::Matrix<double, Nu, Nx> S = Eigen::Matrix<double, Nu, Nx>::Zero();
  Eigen::Matrix<double, Nu, Nu> R = Eigen::Matrix<double, Nu, Nu>::Identity();
  Eigen::Matrix<double, Nx, 1> q = Eigen::Matrix<double, Nx, 1>::Zero();
  Eigen::Matrix<double, Nu, 1> r = Eigen::Matrix<double, Nu, 1>::Zero();
  int nc = 0;  ///< rows of C, D, e in use
  Eigen::Matrix<double, Nu, Nx> C = Eigen::Matrix<double, Nu, Nx>::Zero();
  Eigen::Matrix<double, Nu, Nu> D = Eigen::Matrix<double, Nu, Nu>::Zero();
  Eigen::Matrix<double, Nu, 1> e = Eigen::Matrix<double, Nu, 1>::Zero();
};

template <int Nx>
struct LqTerminal {
  Eigen::Matrix<double, Nx, Nx> Q = Eigen::Matrix<double, Nx, Nx>::Zero();
  Eigen::Matrix<double, Nx, 1> q = Eigen::Matrix<double, Nx, 1>::Zero();
};

enum class LqStatus {
  kOk,
  kRankDeficientConstraints,  ///< some D_k has dependent rows
  kNotPositiveDefinite,       ///< some projected input Hessian is not positive definite
};

/// The recursion's workspace, sized once for `num_stages`. An identity (holds large buffers).
template <int Nx, int Nu>
class RiccatiSolver {
 public:
  using VectorX = Eigen::Matrix<double, Nx, 1>;
  using VectorU = Eigen::Matrix<double, Nu, 1>;

  explicit RiccatiSolver(int num_stages) : work_(static_cast<std::size_t>(num_stages)) {}
  RiccatiSolver(const RiccatiSolver&) = delete;
  RiccatiSolver& operator=(const RiccatiSolver&) = delete;

  int num_stages() const { return static_cast<int>(work_.size()); }

  /// Solves the LQ problem of `stages` (num_stages of them) and `terminal` from dx0; writes the
  /// num_stages + 1 states to dx and the num_stages inputs to du. Allocation-free.
  LqStatus Solve(const LqStage<Nx, Nu>* stages, const LqTerminal<Nx>& terminal, const VectorX& dx0,
                 VectorX* dx, VectorU* du);

 private:
  using MatXX = Eigen::Matrix<double, Nx, Nx>;
  using MatUX = Eigen::Matrix<double, Nu, Nx>;
  using MatUU = Eigen::Matrix<double, Nu, Nu>;
  // Free-direction sizes vary per stage: fixed capacity, dynamic extent.
  using MatZX = Eigen::Matrix<double, Eigen::Dynamic, Nx, Eigen::ColMajor, Nu, Nx>;
  using MatXZ = Eigen::Matrix<double, Nx, Eigen::Dynamic, Eigen::ColMajor, Nx, Nu>;
  using MatUZ = Eigen::Matrix<double, Nu, Eigen::Dynamic, Eigen::ColMajor, Nu, Nu>;
  using MatZZ = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, Nu, Nu>;
  using VecZ = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, Nu, 1>;
  using MatUC = Eigen::Matrix<double, Nu, Eigen::Dynamic, Eigen::ColMajor, Nu, Nu>;

  struct StageWork {
    bool projected = false;
    MatUX P = MatUX::Zero();  // du = P dx + p0 + N z
    VectorU p0 = VectorU::Zero();
    MatUZ N;
    MatZX K;                  // z = K dx + k
    VecZ k;
  };

  std::vector<StageWork> work_;
  // Scratch of the backward pass.
  MatXX V_, Ap_, VA_, Hxx_;
  VectorX v_, bp_, g_;
  MatUX G_;
  MatXZ Bp_, VB_;
  MatZX Hzx_;
  MatZZ Hzz_;
  VecZ hz_;
  MatUC Dt_;
  Eigen::HouseholderQR<MatUC> qr_{Nu, Nu};
  Eigen::LLT<MatZZ> llt_{Nu};
  MatUU Qfull_;
};

template <int Nx, int Nu>
LqStatus RiccatiSolver<Nx, Nu>::Solve(const LqStage<Nx, Nu>* stages, const LqTerminal<Nx>& terminal,
                                      const VectorX& dx0, VectorX* dx, VectorU* du) {
  const int n = num_stages();
  V_ = terminal.Q;
  v_ = terminal.q;
  for (int k = n - 1; k >= 0; --k) {
    const LqStage<Nx, Nu>& s = stages[k];
    StageWork& w = work_[static_cast<std::size_t>(k)];
    const int nc = s.nc;
    const int nz = Nu - nc;
    w.projected = nc > 0;
    MatXX Qp;
    VectorX qp;
    MatZZ Rp(nz, nz);
    VecZ rp(nz);
    MatZX Sp(nz, Nx);
    if (w.projected) {
      Dt_ = s.D.topRows(nc).transpose();
      qr_.compute(Dt_);
      const auto R1 = qr_.matrixQR().topLeftCorner(nc, nc);
      const double scale = R1.diagonal().cwiseAbs().maxCoeff();
      if (!(R1.diagonal().cwiseAbs().minCoeff() > 1e-10 * (scale > 0.0 ? scale : 1.0))) {
        return LqStatus::kRankDeficientConstraints;
      }
      Qfull_ = qr_.householderQ();
      // Y = R1^-T [C e]  (nc rows).
      MatZX Y_C = s.C.topRows(nc);
      R1.transpose().template triangularView<Eigen::Lower>().solveInPlace(Y_C);
      VecZ y_e = s.e.head(nc);
      R1.transpose().template triangularView<Eigen::Lower>().solveInPlace(y_e);
      w.P.noalias() = -Qfull_.leftCols(nc) * Y_C;
      w.p0.noalias() = -Qfull_.leftCols(nc) * y_e;
      w.N = Qfull_.rightCols(nz);
      // Projected dynamics and cost.
      Ap_ = s.A;
      Ap_.noalias() += s.B * w.P;
      bp_ = s.b;
      bp_.noalias() += s.B * w.p0;
      Bp_.noalias() = s.B * w.N;
      G_ = s.S;
      G_.noalias() += s.R * w.P;
      Qp = s.Q;
      Qp.noalias() += w.P.transpose() * G_;
      Qp.noalias() += s.S.transpose() * w.P;
      const VectorU r_eff = s.r + s.R * w.p0;
      qp = s.q;
      qp.noalias() += w.P.transpose() * r_eff;
      qp.noalias() += s.S.transpose() * w.p0;
      Sp.noalias() = w.N.transpose() * G_;
      const MatUZ RN = s.R * w.N;
      Rp.noalias() = w.N.transpose() * RN;
      rp.noalias() = w.N.transpose() * r_eff;
    } else {
      Ap_ = s.A;
      bp_ = s.b;
      Bp_ = s.B;
      Qp = s.Q;
      qp = s.q;
      Sp = s.S;
      Rp = s.R;
      rp = s.r;
    }
    // Riccati step on the free directions.
    VA_.noalias() = V_ * Ap_;
    VB_.noalias() = V_ * Bp_;
    g_ = v_;
    g_.noalias() += V_ * bp_;
    Hxx_ = Qp;
    Hxx_.noalias() += Ap_.transpose() * VA_;
    Hzx_ = Sp;
    Hzx_.noalias() += Bp_.transpose() * VA_;
    Hzz_ = Rp;
    Hzz_.noalias() += Bp_.transpose() * VB_;
    hz_ = rp;
    hz_.noalias() += Bp_.transpose() * g_;
    llt_.compute(Hzz_);
    if (llt_.info() != Eigen::Success) return LqStatus::kNotPositiveDefinite;
    w.K = -Hzx_;
    llt_.solveInPlace(w.K);
    w.k = -hz_;
    llt_.solveInPlace(w.k);
    // V = Hxx + Hzx' K, v = q' + A'^T g + Hzx' k.
    V_ = Hxx_;
    V_.noalias() += Hzx_.transpose() * w.K;
    V_ = 0.5 * (V_ + V_.transpose()).eval();
    v_ = qp;
    v_.noalias() += Ap_.transpose() * g_;
    v_.noalias() += Hzx_.transpose() * w.k;
  }
  // Forward pass.
  dx[0] = dx0;
  for (int k = 0; k < n; ++k) {
    const LqStage<Nx, Nu>& s = stages[k];
    const StageWork& w = work_[static_cast<std::size_t>(k)];
    VecZ z = w.k;
    z.noalias() += w.K * dx[k];
    if (w.projected) {
      du[k] = w.p0;
      du[k].noalias() += w.P * dx[k];
      du[k].noalias() += w.N * z;
    } else {
      du[k] = z;
    }
    dx[k + 1] = s.b;
    dx[k + 1].noalias() += s.A * dx[k];
    dx[k + 1].noalias() += s.B * du[k];
  }
  return LqStatus::kOk;
}

}  // namespace surefoot::mpc
