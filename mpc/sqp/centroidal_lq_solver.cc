#include "mpc/sqp/centroidal_lq_solver.h"

#include <algorithm>
#include <cmath>

namespace surefoot::mpc {
namespace {

// Rows of A that differ from the identity, and the force block of B (see the header).
constexpr int kDynRow = idx::kAngularMomentum;  // 3
constexpr int kDynRows = 9;                     // rows 3..11
constexpr int kForceRows = 6;                   // rows 0..5 of B
constexpr int kForces = 12;

// C += alpha A B for a column-major A with kRows rows, over k inner terms and kCols columns of
// C: each column of C is accumulated in registers and each B(p, j) broadcast once. For these
// small sizes this takes about two thirds of the instructions of Eigen's lazy product and none
// of its GEMM's packing.
template <int kRows, int kCols, typename TA, typename TB, typename TC>
inline void AddProduct(const TA& A, const TB& B, TC&& C, int k, double alpha = 1.0) {
  for (int j = 0; j < kCols; ++j) {
    Eigen::Matrix<double, kRows, 1> c = C.col(j);
    for (int p = 0; p < k; ++p) c.noalias() += A.col(p) * (alpha * B(p, j));
    C.col(j) = c;
  }
}

// The lower triangle (and some of the upper) of C += alpha A B for 24 x 24 C, in three column
// blocks of eight: two thirds of the work, for a C that is symmetric.
template <typename TA, typename TB, typename TC>
inline void AddProductLower(const TA& A, const TB& B, TC&& C, int k, double alpha = 1.0) {
  AddProduct<24, 8>(A.template middleRows<24>(0), B.template middleCols<8>(0),
                    C.template block<24, 8>(0, 0), k, alpha);
  AddProduct<16, 8>(A.template middleRows<16>(8), B.template middleCols<8>(8),
                    C.template block<16, 8>(8, 8), k, alpha);
  AddProduct<8, 8>(A.template middleRows<8>(16), B.template middleCols<8>(16),
                   C.template block<8, 8>(16, 16), k, alpha);
}

}  // namespace

CentroidalLqSolver::CentroidalLqSolver(int num_stages, bool use_structure)
    : work_(static_cast<std::size_t>(num_stages)), generic_(num_stages), use_structure_(use_structure) {}

bool CentroidalLqSolver::HasStructure(const Stage& s) {
  StageWork scratch;
  return CheckStructure(s, &scratch);
}

bool CentroidalLqSolver::CheckStructure(const Stage& s, StageWork* w) {
  using Rows3 = Eigen::Matrix<double, 3, kStateDim>;
  using Block12 = Eigen::Matrix<double, 12, 12>;
  return s.A.topRows<3>() == Rows3::Identity() && s.A.bottomLeftCorner<12, 12>().isZero(0.0) &&
         s.A.bottomRightCorner<12, 12>() == Block12::Identity() &&
         s.B.middleRows<6>(6).isZero(0.0) && s.B.topRightCorner<6, 12>().isZero(0.0) &&
         s.B.bottomLeftCorner<12, 12>().isZero(0.0) &&
         s.B.bottomRightCorner<12, 12>() == s.B(12, 12) * Block12::Identity() &&
         AssignRows(s, w);
}

bool CentroidalLqSolver::AssignRows(const Stage& s, StageWork* w) {
  for (Group& g : w->groups) g.num_rows = 0;
  for (int r = 0; r < s.nc; ++r) {
    int group = -1;
    for (int g = 0; g < kGroups; ++g) {
      if (s.D.row(r).segment<3>(3 * g).isZero(0.0)) continue;
      if (group >= 0) return false;  // spans two groups
      group = g;
    }
    if (group < 0) return false;  // a zero row: rank deficient, the generic solver reports it
    Group& g = w->groups[static_cast<std::size_t>(group)];
    if (g.num_rows == 3) return false;  // more rows than columns: rank deficient
    g.rows[static_cast<std::size_t>(g.num_rows++)] = r;
  }
  return true;
}

LqStatus CentroidalLqSolver::Solve(const Stage* stages, const Terminal& terminal,
                                   const StateVector& dx0, StateVector* dx, InputVector* du) {
  const int n = num_stages();
  bool structured = use_structure_;
  for (int k = 0; k < n && structured; ++k) {
    structured = CheckStructure(stages[k], &work_[static_cast<std::size_t>(k)]);
  }
  last_structured_ = structured;
  if (!structured) return generic_.Solve(stages, terminal, dx0, dx, du);

  V_ = terminal.Q;
  v_ = terminal.q;
  for (int k = n - 1; k >= 0; --k) {
    const LqStatus status = SolveStage(stages[k], &work_[static_cast<std::size_t>(k)]);
    if (status != LqStatus::kOk) return status;
  }
  dx[0] = dx0;
  for (int k = 0; k < n; ++k) {
    const Stage& s = stages[k];
    const StageWork& w = work_[static_cast<std::size_t>(k)];
    // z = -L^-T (Y dx + y), by back substitution.
    InputVector z;
    for (int i = 0; i < w.nz; ++i) z(i) = w.Y.row(i).dot(dx[k]) + w.y(i);
    for (int i = w.nz - 1; i >= 0; --i) {
      double t = z(i);
      for (int j = i + 1; j < w.nz; ++j) t -= w.L(j, i) * z(j);
      z(i) = t / w.L(i, i);
    }
    du[k] = w.p0;
    if (w.force_feedback) {
      du[k].noalias() += w.P * dx[k];
    } else {
      du[k].tail<12>().noalias() += w.P.bottomRows<12>() * dx[k];
    }
    for (int gi = 0; gi < kGroups; ++gi) {
      const Group& g = w.groups[static_cast<std::size_t>(gi)];
      for (int c = g.num_rows; c < 3; ++c) {
        du[k].segment<3>(3 * gi) -= g.Q.col(c) * z(g.z_offset + c - g.num_rows);
      }
    }
    // dx' = A dx + B du + b with the structure of A and B.
    dx[k + 1] = dx[k] + s.b;
    dx[k + 1].segment<kDynRows>(kDynRow).noalias() += s.A.middleRows<kDynRows>(kDynRow) * dx[k];
    dx[k + 1].segment<kDynRows>(kDynRow) -= dx[k].segment<kDynRows>(kDynRow);
    dx[k + 1].head<kForceRows>().noalias() += s.B.topLeftCorner<kForceRows, kForces>() * du[k].head<kForces>();
    dx[k + 1].tail<12>() += s.B(12, 12) * du[k].tail<12>();
  }
  return LqStatus::kOk;
}

bool CentroidalLqSolver::ProjectGroup(const Stage& s, int gi, StageWork* w) {
  Group& g = w->groups[static_cast<std::size_t>(gi)];
  const int nc = g.num_rows;
  const int c0 = 3 * gi;
  g.Q.setIdentity();
  g.has_feedback = false;
  w->P.middleRows<3>(c0).setZero();
  w->p0.segment<3>(c0).setZero();
  if (nc == 0) return true;
  Eigen::Matrix<double, 3, kStateDim, Eigen::RowMajor> Y = Eigen::Matrix<double, 3, kStateDim, Eigen::RowMajor>::Zero();
  Vector3 y = Vector3::Zero();
  Matrix3 Dt = Matrix3::Zero();  // D_g' in its first nc columns
  for (int i = 0; i < nc; ++i) {
    const int r = g.rows[static_cast<std::size_t>(i)];
    Dt.col(i) = s.D.row(r).segment<3>(c0).transpose();
    Y.row(i) = s.C.row(r);
    y(i) = s.e(r);
  }
  g.has_feedback = !Y.topRows(nc).isZero(0.0);
  Matrix3 R = Matrix3::Identity();  // D_g' = Q [R1; 0]
  if (nc == 3 && Dt.isIdentity(0.0)) {
    // A foot's force set directly (a swing foot's zero force): Q = R1 = I.
  } else if (nc == 1) {
    const Eigen::HouseholderQR<Vector3> qr(Dt.col(0));
    g.Q = qr.householderQ();
    R(0, 0) = qr.matrixQR()(0, 0);
  } else if (nc == 2) {
    const Eigen::HouseholderQR<Eigen::Matrix<double, 3, 2>> qr(Dt.leftCols<2>());
    g.Q = qr.householderQ();
    R.topLeftCorner<2, 2>() = qr.matrixQR().topLeftCorner<2, 2>().triangularView<Eigen::Upper>();
  } else {
    const Eigen::HouseholderQR<Matrix3> qr(Dt);
    g.Q = qr.householderQ();
    R = qr.matrixQR().triangularView<Eigen::Upper>();
  }
  const auto diagonal = R.diagonal().head(nc).cwiseAbs();
  const double scale = diagonal.maxCoeff();
  if (!(diagonal.minCoeff() > 1e-10 * (scale > 0.0 ? scale : 1.0))) return false;
  // [P; p0] = -Q1 R1^-T [C_g; e_g] (forward substitution over at most three rows).
  for (int i = 0; i < nc; ++i) {
    for (int k = 0; k < i; ++k) {
      Y.row(i) -= R(k, i) * Y.row(k);
      y(i) -= R(k, i) * y(k);
    }
    Y.row(i) /= R(i, i);
    y(i) /= R(i, i);
  }
  for (int i = 0; i < nc; ++i) {
    if (g.has_feedback) {
      for (int r = 0; r < 3; ++r) w->P.row(c0 + r) -= g.Q(r, i) * Y.row(i);
    }
    w->p0.segment<3>(c0) -= g.Q.col(i) * y(i);
  }
  return true;
}

LqStatus CentroidalLqSolver::SolveStage(const Stage& s, StageWork* w) {
  const auto Ar = s.A.middleRows<kDynRows>(kDynRow);
  // Row-major, so that Bf' is a column-major operand.
  const Eigen::Matrix<double, kForceRows, kForces, Eigen::RowMajor> Bf =
      s.B.topLeftCorner<kForceRows, kForces>();
  const double beta = s.B(12, 12);

  // The stage's Hessian and gradient with the value function V, v of the next state.
  // V A = V with columns 3..11 replaced by V[:, 3..11] Ar (A is the identity elsewhere); as V is
  // symmetric, A' V = (V A)' =: T and A' V A = T A likewise.
  VA_ = V_;
  VA_.middleCols<kDynRows>(kDynRow).setZero();
  AddProduct<kStateDim, kStateDim>(V_.middleCols<kDynRows>(kDynRow), Ar, VA_, kDynRows);
  T_ = VA_.transpose();
  Hxx_ = T_;
  Hxx_.middleCols<kDynRows>(kDynRow).setZero();
  // Only the lower triangle of the symmetric matrices V, Hxx is kept up to date until the end.
  AddProductLower(T_.middleCols<kDynRows>(kDynRow), Ar, Hxx_, kDynRows);
  Hxx_ += s.Q;
  g_ = v_;
  g_.noalias() += V_ * s.b;
  hx_ = g_;
  hx_.segment<kDynRows>(kDynRow).setZero();
  hx_.noalias() += Ar.transpose() * g_.segment<kDynRows>(kDynRow);
  hx_ += s.q;
  hu_.head<kForces>() = s.r.head<kForces>();
  hu_.head<kForces>().noalias() += Bf.transpose() * g_.head<kForceRows>();
  hu_.tail<12>() = s.r.tail<12>() + beta * g_.tail<12>();
  // Hux = S + B' V A: its force rows are (T[:, 0..5] Bf)', its joint-velocity rows beta (VA)[12..].
  Hux_.topRows<kForces>().setZero();
  AddProduct<kStateDim, kForces>(T_.leftCols<kForceRows>(), Bf, Hux_.topRows<kForces>().transpose(),
                                 kForceRows);
  Hux_.bottomRows<12>() = beta * VA_.bottomRows<12>();
  Hux_ += s.S;
  // Huu = R + B' V B with Z = V[:, 0..5] Bf.
  Z_.setZero();
  AddProduct<kStateDim, kForces>(V_.leftCols<kForceRows>(), Bf, Z_, kForceRows);
  Huu_ = s.R;
  AddProduct<kForces, kForces>(Bf.transpose(), Z_.topRows<kForceRows>(),
                               Huu_.topLeftCorner<kForces, kForces>(), kForceRows);
  Huu_.bottomLeftCorner<12, kForces>() += beta * Z_.bottomRows<12>();
  Huu_.topRightCorner<kForces, 12>() += beta * Z_.bottomRows<12>().transpose();
  Huu_.bottomRightCorner<12, 12>() += (beta * beta) * V_.bottomRightCorner<12, 12>();

  // The equalities group by group: du_g = P_g dx + p0_g + N_g z_g.
  int nz = 0;
  w->force_feedback = false;
  for (int gi = 0; gi < kGroups; ++gi) {
    Group& g = w->groups[static_cast<std::size_t>(gi)];
    g.z_offset = nz;
    nz += 3 - g.num_rows;
    if (!ProjectGroup(s, gi, w)) return LqStatus::kRankDeficientConstraints;
    if (gi < 4 && g.has_feedback) w->force_feedback = true;
  }
  w->nz = nz;

  // HP = Huu P, M = Hux + HP (z's coupling to dx), m = hu + Huu p0 (P's rows are zero where no
  // group has feedback: the forces' rows, unless a force equality depends on dx).
  HP_.setZero();
  if (w->force_feedback) {
    AddProduct<kInputDim, kStateDim>(Huu_, w->P, HP_, kInputDim);
  } else {
    AddProduct<kInputDim, kStateDim>(Huu_.rightCols<12>(), w->P.bottomRows<12>(), HP_, 12);
  }
  m_ = hu_;
  m_.noalias() += Huu_ * w->p0;
  M_ = Hux_ + HP_;
  // Hzx' = M' N, hz = N' m, HN = Huu N, group by group (N = I on free groups).
  for (int gi = 0; gi < kGroups; ++gi) {
    const Group& g = w->groups[static_cast<std::size_t>(gi)];
    const int nc = g.num_rows;
    if (nc == 3) continue;
    const int c0 = 3 * gi;
    if (nc == 0) {
      HzxT_.middleCols<3>(g.z_offset) = M_.middleRows<3>(c0).transpose();
      hz_.segment<3>(g.z_offset) = m_.segment<3>(c0);
      HN_.middleCols<3>(g.z_offset) = Huu_.middleCols<3>(c0);
      continue;
    }
    for (int c = nc; c < 3; ++c) {
      const int z = g.z_offset + c - nc;
      HzxT_.col(z).noalias() = M_.middleRows<3>(c0).transpose() * g.Q.col(c);
      hz_(z) = m_.segment<3>(c0).dot(g.Q.col(c));
      HN_.col(z).noalias() = Huu_.middleCols<3>(c0) * g.Q.col(c);
    }
  }
  // Hzz = N' Huu N.
  for (int gi = 0; gi < kGroups; ++gi) {
    const Group& g = w->groups[static_cast<std::size_t>(gi)];
    const int nc = g.num_rows;
    for (int c = nc; c < 3; ++c) {
      const int z = g.z_offset + c - nc;
      for (int z2 = 0; z2 < nz; ++z2) Hzz_(z, z2) = g.Q.col(c).dot(HN_.col(z2).segment<3>(3 * gi));
    }
  }

  // Minimising over z: Hzz = L L', Y = L^-1 Hzx, y = L^-1 hz; z = -L^-T (Y dx + y) and the value
  // function gains -Y'Y and -Y'y.
  InputMatrix& L = w->L;
  for (int j = 0; j < nz; ++j) {
    double d = Hzz_(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return LqStatus::kNotPositiveDefinite;
    L(j, j) = std::sqrt(d);
    for (int i = j + 1; i < nz; ++i) {
      double t = 0.5 * (Hzz_(i, j) + Hzz_(j, i));
      for (int k = 0; k < j; ++k) t -= L(i, k) * L(j, k);
      L(i, j) = t / L(j, j);
    }
  }
  for (int i = 0; i < nz; ++i) {
    Eigen::Matrix<double, 1, kStateDim> row = HzxT_.col(i).transpose();
    double yi = hz_(i);
    for (int k = 0; k < i; ++k) {
      row -= L(i, k) * w->Y.row(k);
      yi -= L(i, k) * w->y(k);
    }
    w->Y.row(i) = row / L(i, i);
    w->y(i) = yi / L(i, i);
  }
  V_ = Hxx_;
  v_ = hx_;
  AddProductLower(w->Y.transpose(), w->Y, V_, nz, -1.0);
  v_.noalias() -= w->Y.topRows(nz).transpose() * w->y.head(nz);
  // V += P' W + W' P with W = Hux + HP / 2 (= P' Hux + Hux' P + P' Huu P); v += P' m + Hux' p0.
  W_ = Hux_ + 0.5 * HP_;
  PW_.setZero();
  if (w->force_feedback) {
    AddProduct<kStateDim, kStateDim>(w->P.transpose(), W_, PW_, kInputDim);
  } else {
    AddProduct<kStateDim, kStateDim>(w->P.bottomRows<12>().transpose(), W_.bottomRows<12>(), PW_, 12);
  }
  v_.noalias() += w->P.transpose() * m_;
  v_.noalias() += Hux_.transpose() * w->p0;
  V_ += PW_ + PW_.transpose();
  V_.triangularView<Eigen::StrictlyUpper>() = V_.transpose();
  return LqStatus::kOk;
}

}  // namespace surefoot::mpc
