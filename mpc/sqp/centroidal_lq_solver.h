#pragma once
/// @file
/// The SQP's LQ subproblem (mpc/sqp/riccati.h) solved by a Riccati recursion that exploits the
/// structure of the centroidal model's linearisation (mpc/ocp/types.h layout, explicit Euler):
///
///   - A = I + h df/dx differs from the identity only in rows 3..11 (the angular momentum and the
///     base pose): the linear momentum's rate depends on the forces alone and the joints'
///     on the joint velocities alone;
///   - B = h df/du is zero but for the forces' block in rows 0..5 and beta I (beta = h) from the
///     joint velocities to the joint positions;
///   - each equality row acts on one foot's force or one leg's joint velocities only (stance foot
///     velocity, swing zero force, swing normal velocity), so the projection onto the equalities'
///     null space splits into eight 3-column groups, each with its own 3x3 QR.
///
/// The recursion is the unprojected one: H = [Q + A'VA, (S + B'VA)'; S + B'VA, R + B'VB] with the
/// structure above, then the stage's equalities are eliminated on the input side
/// (du = P dx + p0 + N z, N an orthonormal basis of each group's null space) and z minimised
/// exactly. The result is the same LQ solution as RiccatiSolver's (the same projection onto the
/// same null space, up to the basis inside it and round-off); tests/mpc/centroidal_lq_solver_test.cc
/// compares them. A problem with any stage outside this structure (checked exactly, every Solve)
/// is handed to RiccatiSolver whole, so the result never depends on the structure holding.
///
/// Real-time: after construction Solve allocates nothing, locks nothing and throws nothing.

#include <array>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include "mpc/ocp/types.h"
#include "mpc/sqp/riccati.h"

namespace surefoot::mpc {

/// An identity (holds the recursion's buffers, sized once for `num_stages`).
class CentroidalLqSolver {
 public:
  using Stage = LqStage<kStateDim, kInputDim>;
  using Terminal = LqTerminal<kStateDim>;

  /// `use_structure` false: every Solve goes to RiccatiSolver (for comparisons).
  explicit CentroidalLqSolver(int num_stages, bool use_structure = true);
  CentroidalLqSolver(const CentroidalLqSolver&) = delete;
  CentroidalLqSolver& operator=(const CentroidalLqSolver&) = delete;

  int num_stages() const { return static_cast<int>(work_.size()); }

  /// As RiccatiSolver::Solve: solves the LQ problem of `stages` (num_stages of them) and
  /// `terminal` from dx0; writes num_stages + 1 states to dx and num_stages inputs to du.
  /// Allocation-free.
  LqStatus Solve(const Stage* stages, const Terminal& terminal, const StateVector& dx0,
                 StateVector* dx, InputVector* du);

  /// Whether the last Solve used the structured recursion (false: it handed the problem to
  /// RiccatiSolver because a stage broke the structure).
  bool last_solve_structured() const { return last_structured_; }

  /// Whether `stage` has the structure of the file comment (exact zeros).
  static bool HasStructure(const Stage& stage);

 private:
  static constexpr int kGroups = kInputDim / 3;  // 4 feet's forces, 4 legs' joint velocities
  // Row-major where rows are the unit of work (one input, one free direction).
  using RowsX = Eigen::Matrix<double, kInputDim, kStateDim, Eigen::RowMajor>;

  // One group's equality rows and the orthonormal basis of its projection.
  struct Group {
    int num_rows = 0;                 // equality rows acting on this group (0: free)
    std::array<int, 3> rows{};        // their indices in the stage's C, D, e
    bool has_feedback = false;        // its rows of P are not zero (some row depends on dx)
    Matrix3 Q = Matrix3::Identity();  // its last 3 - num_rows columns span the null space
    int z_offset = 0;                 // first free direction of this group in z
  };
  // The stage's solution: du = P dx + p0 + N z, z = -L^-T (Y dx + y) with L L' = Hzz.
  struct StageWork {
    std::array<Group, kGroups> groups;
    bool force_feedback = false;      // a force group has feedback (else P's rows 0..11 are 0)
    RowsX P = RowsX::Zero();
    InputVector p0 = InputVector::Zero();
    int nz = 0;
    InputMatrix L = InputMatrix::Zero();  // lower triangle of the leading nz x nz block
    RowsX Y = RowsX::Zero();              // leading nz rows: L^-1 Hzx
    InputVector y = InputVector::Zero();  // leading nz entries: L^-1 hz
  };

  // HasStructure, sorting the stage's equality rows into work's groups.
  static bool CheckStructure(const Stage& stage, StageWork* work);
  // Sorts the stage's equality rows into groups; false when a row spans groups or is zero.
  static bool AssignRows(const Stage& stage, StageWork* work);
  // The projection of group `gi` (P's rows, p0, Q); false when its rows are dependent.
  static bool ProjectGroup(const Stage& stage, int gi, StageWork* work);
  LqStatus SolveStage(const Stage& s, StageWork* w);

  std::vector<StageWork> work_;
  RiccatiSolver<kStateDim, kInputDim> generic_;
  bool use_structure_ = true;
  bool last_structured_ = false;
  // Scratch of the backward pass (the value function V, v of the next state, then this one's).
  StateMatrix V_, VA_, T_, Hxx_, PW_;
  StateVector v_, g_, hx_;
  RowsX Hux_, M_, W_;
  InputStateMatrix HP_;
  Eigen::Matrix<double, kStateDim, kInputDim> HzxT_;  // Hzx', column z: free direction z
  Eigen::Matrix<double, kStateDim, 12> Z_;
  InputMatrix Huu_, HN_, Hzz_;
  InputVector hu_, m_, hz_;
};

}  // namespace surefoot::mpc
