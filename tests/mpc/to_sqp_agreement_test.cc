// The SQP (mpc/sqp) and Ipopt (mpc/to) on the same small problem: one swing of a crawl over a
// 0.6 s horizon with the inequalities as relaxed barriers, the SQP's NLP exactly, solved by both
// to convergence. They must reach the same optimum.

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc/to/stride_optimizer.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

// Stationarity of the SQP's point in the NLP both solve (mpc/to/transcription.h, inequalities as
// barriers): min over multipliers of |grad cost + J' lambda| (max norm, x_0 excluded: it is
// fixed), relative to |grad cost|.
double CalcKktResidual(const OptimalControlProblem& problem, const SqpSolver& sqp) {
  InequalityTreatment soft;
  soft.hard = false;
  StrideTranscription nlp(problem, soft, TranscriptionHessian::kNone);
  const Policy& policy = sqp.policy();
  nlp.Setup(policy.start_time(), policy.states().front(), sqp.num_stages(), sqp.stage_duration());
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  std::vector<double> z(static_cast<std::size_t>(n));
  for (int k = 0; k <= sqp.num_stages(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    Eigen::Map<StateVector> x(z.data() + StrideTranscription::StateOffset(k));
    x = policy.states()[s];
    if (k == sqp.num_stages()) break;
    Eigen::Map<InputVector> u(z.data() + StrideTranscription::InputOffset(k));
    u = policy.inputs()[s];
  }
  nlp.SetPoint(z.data());
  Eigen::VectorXd gradient(n);
  nlp.CalcCostGradient(gradient.data());
  const int nnz = nlp.num_jacobian_nonzeros();
  std::vector<int> rows(static_cast<std::size_t>(nnz)), cols(static_cast<std::size_t>(nnz));
  std::vector<double> values(static_cast<std::size_t>(nnz));
  nlp.GetJacobianStructure(rows.data(), cols.data());
  nlp.CalcConstraintJacobian(values.data());
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(m, n);
  for (std::size_t i = 0; i < values.size(); ++i) jacobian(rows[i], cols[i]) += values[i];
  const int free = n - kStateDim;
  const Eigen::MatrixXd Jt = jacobian.rightCols(free).transpose();
  const Eigen::VectorXd g = gradient.tail(free);
  const Eigen::VectorXd lambda = Jt.colPivHouseholderQr().solve(-g);
  return (g + Jt * lambda).lpNorm<Eigen::Infinity>() / g.lpNorm<Eigen::Infinity>();
}

TEST(ToSqpAgreementTest, SqpAndIpoptReachTheSameOptimum) {
  const CentroidalModel& model = testing::AliengoCentroidal();
  config::MpcConfig mpc = testing::TestMpcConfig();
  mpc.horizon_s = 0.6;
  mpc.dt_s = 0.05;
  OptimalControlProblem problem = MakeLocomotionProblem(model, mpc);
  const StateVector x0 = testing::NominalStandingState();
  config::GaitConfig gait;
  gait.stride_duration_s = 2.4;  // a 0.6 s slot: stand 0.3 s, then FR swings 0.3 s
  CrawlRequest request;
  request.first_leg = 0;
  request.num_swings = 1;
  request.base_displacement_B = Vector3(0.025, 0.0, 0.0);
  problem.plan = MakeCrawlPlan(model, x0, 0.0, gait, request);

  SqpSettings sqp_settings = MakeSqpSettings(mpc);
  sqp_settings.iterations = 100;
  sqp_settings.stop_at_convergence = true;
  sqp_settings.cost_tolerance = 1e-10;
  sqp_settings.g_min = 1e-9;
  SqpSolver sqp(problem, mpc, sqp_settings);
  ASSERT_EQ(sqp.Solve(0.0, x0), SqpStatus::kConverged)
      << "after " << sqp.info().iterations << " iterations, violation " << sqp.info().constraint_violation;

  ToSettings to_settings;
  to_settings.horizon_s = mpc.horizon_s;
  to_settings.dt_s = mpc.dt_s;
  to_settings.inequalities.hard = false;
  to_settings.tolerance = 1e-9;
  to_settings.max_cpu_time_s = 600.0;  // room for sanitizer builds
  StrideOptimizer ipopt(problem, to_settings);
  ASSERT_EQ(ipopt.Solve(0.0, x0), ToStatus::kSolved) << ipopt.info().message;

  // The same grid.
  ASSERT_EQ(ipopt.num_intervals(), sqp.num_stages());
  ASSERT_NEAR(ipopt.interval(), sqp.stage_duration(), 1e-15);
  // The same optimal cost, and both points satisfy the KKT conditions: Ipopt's residuals are
  // small, and the SQP's point is feasible and stationary.
  const double cost_sqp = sqp.info().cost;
  const double cost_ipopt = ipopt.info().cost;
  EXPECT_LT(std::abs(cost_sqp - cost_ipopt), 1e-4 * std::abs(cost_ipopt))
      << "SQP " << cost_sqp << ", Ipopt " << cost_ipopt;
  EXPECT_LT(ipopt.info().dual_infeasibility, 1e-6);
  EXPECT_LT(ipopt.info().constraint_violation, 1e-8);
  EXPECT_LT(sqp.info().constraint_violation, 1e-6);
  EXPECT_LT(CalcKktResidual(problem, sqp), 1e-6);
  // The same trajectory.
  const StrideTrajectory& traj = ipopt.trajectory();
  const Policy& policy = sqp.policy();
  double state_error = 0.0, force_error = 0.0;
  for (int k = 0; k <= ipopt.num_intervals(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    state_error = std::max(state_error, (traj.states[s] - policy.states()[s]).lpNorm<Eigen::Infinity>());
    if (k == ipopt.num_intervals()) break;
    force_error = std::max(force_error, (traj.inputs[s] - policy.inputs()[s]).head<12>().lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(state_error, 1e-4);
  EXPECT_LT(force_error, 1e-2);  // N, of forces near 60 N
}

}  // namespace
}  // namespace surefoot::mpc

