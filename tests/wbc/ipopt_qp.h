#pragma once
// Reference solutions of dense QPs by Ipopt (an interior-point method: an independent algorithm),
// for checking DenseQpSolver. Not real-time; test use only.

#include <Eigen/Core>

#include "tests/wbc/qp_test_problems.h"

namespace surefoot::wbc::testing {

struct IpoptQpResult {
  bool solved = false;      // Ipopt reported Solve_Succeeded
  bool infeasible = false;  // Ipopt reported Infeasible_Problem_Detected
  Eigen::VectorXd x;
  double objective = 0.0;
};

// Solves `problem` with Ipopt (tol 1e-10, no bound relaxation), printing nothing.
IpoptQpResult SolveWithIpopt(const QpProblem& problem);

}  // namespace surefoot::wbc::testing
