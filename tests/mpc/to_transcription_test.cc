// The stride TO's NLP (mpc/to/transcription.h) against finite differences and against the
// problem it transcribes: constraint Jacobian, cost gradient, Gauss-Newton Hessian, bounds.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc/to/transcription.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

// A short crawl (FR swings, then RL) with a safe region at every touch-down, so that every kind
// of row appears: dynamics, stance and swing equalities, friction cone, force limits, foot
// placement, and the joint limits as bounds.
class ToTranscriptionTest : public ::testing::Test {
 protected:
  ToTranscriptionTest()
      : problem_(MakeLocomotionProblem(testing::AliengoCentroidal(), testing::TestMpcConfig())) {
    const CentroidalModel& model = testing::AliengoCentroidal();
    x0_ = testing::NominalStandingState();
    config::GaitConfig gait;
    gait.stride_duration_s = 1.6;
    CrawlRequest request;
    request.first_leg = 0;
    request.num_swings = 2;
    request.base_displacement_B = Vector3(0.05, 0.0, 0.0);
    problem_.plan = MakeCrawlPlan(model, x0_, 0.0, gait, request);
    for (int j = 0; j < problem_.plan.schedule.num_swings(); ++j) {
      TouchdownTarget& td = problem_.plan.touchdowns[static_cast<std::size_t>(j)];
      td.has_region = true;
      td.region.A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0;
      const Vector2 c = td.p_WF.head<2>();
      td.region.b << -(c.x() - 0.05), c.x() + 0.05, -(c.y() - 0.05), c.y() + 0.05;
    }
  }

  // A random point near the initial guess.
  std::vector<double> RandomPoint(const StrideTranscription& tr, unsigned seed) const {
    std::vector<double> z(static_cast<std::size_t>(tr.num_variables()));
    tr.GetInitialGuess(z.data());
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int k = 0; k <= tr.num_intervals(); ++k) {
      for (int i = 0; i < kStateDim; ++i) {
        z[static_cast<std::size_t>(StrideTranscription::StateOffset(k) + i)] += 0.03 * uni(rng);
      }
      if (k == tr.num_intervals()) break;
      for (int i = 0; i < kInputDim; ++i) {
        z[static_cast<std::size_t>(StrideTranscription::InputOffset(k) + i)] +=
            (i < idx::kJointVelocities ? 10.0 : 0.3) * uni(rng);
      }
    }
    return z;
  }

  // The sparse Jacobian as a dense matrix.
  static Eigen::MatrixXd DenseJacobian(StrideTranscription* tr, const std::vector<double>& z) {
    const int nnz = tr->num_jacobian_nonzeros();
    std::vector<int> rows(static_cast<std::size_t>(nnz)), cols(static_cast<std::size_t>(nnz));
    std::vector<double> values(static_cast<std::size_t>(nnz));
    tr->GetJacobianStructure(rows.data(), cols.data());
    tr->SetPoint(z.data());
    tr->CalcConstraintJacobian(values.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(tr->num_constraints(), tr->num_variables());
    for (std::size_t e = 0; e < values.size(); ++e) J(rows[e], cols[e]) += values[e];
    return J;
  }

  static Eigen::VectorXd Constraints(StrideTranscription* tr, const std::vector<double>& z) {
    Eigen::VectorXd g(tr->num_constraints());
    tr->SetPoint(z.data());
    tr->CalcConstraints(g.data());
    return g;
  }

  OptimalControlProblem problem_;
  StateVector x0_;
};

TEST_F(ToTranscriptionTest, ConstraintJacobianMatchesFiniteDifferences) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  tr.Setup(0.0, x0_, 8, 0.1);
  const std::vector<double> z = RandomPoint(tr, 3);
  const Eigen::MatrixXd J = DenseJacobian(&tr, z);
  Eigen::MatrixXd J_fd(J.rows(), J.cols());
  constexpr double kStep = 1e-6;
  for (int i = 0; i < tr.num_variables(); ++i) {
    std::vector<double> zp = z, zm = z;
    zp[static_cast<std::size_t>(i)] += kStep;
    zm[static_cast<std::size_t>(i)] -= kStep;
    J_fd.col(i) = (Constraints(&tr, zp) - Constraints(&tr, zm)) / (2.0 * kStep);
  }
  // Entries outside the pattern would show here as differences, as would wrong values.
  const double scale = std::max(1.0, J_fd.cwiseAbs().maxCoeff());
  EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff() / scale, 1e-6)
      << "largest error at the Jacobian of " << J.rows() << " rows x " << J.cols() << " columns";
}

TEST_F(ToTranscriptionTest, CostGradientMatchesFiniteDifferences) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  tr.Setup(0.0, x0_, 8, 0.1);
  const std::vector<double> z = RandomPoint(tr, 4);
  Eigen::VectorXd grad(tr.num_variables());
  tr.SetPoint(z.data());
  tr.CalcCostGradient(grad.data());
  Eigen::VectorXd grad_fd(tr.num_variables());
  constexpr double kStep = 1e-6;
  for (int i = 0; i < tr.num_variables(); ++i) {
    std::vector<double> zp = z, zm = z;
    zp[static_cast<std::size_t>(i)] += kStep;
    zm[static_cast<std::size_t>(i)] -= kStep;
    tr.SetPoint(zp.data());
    const double fp = tr.CalcCost();
    tr.SetPoint(zm.data());
    grad_fd(i) = (fp - tr.CalcCost()) / (2.0 * kStep);
  }
  EXPECT_LT((grad - grad_fd).cwiseAbs().maxCoeff() / std::max(1.0, grad_fd.cwiseAbs().maxCoeff()), 1e-6);
}

TEST_F(ToTranscriptionTest, BarrierModeCostIsTheSqpCost) {
  // All inequalities soft: the objective at a point is the SQP's sum of h times the running cost
  // (costs plus every barrier) and the final cost.
  InequalityTreatment soft;
  soft.hard = false;
  StrideTranscription tr(problem_, soft);
  const int n = 8;
  const double h = 0.1;
  tr.Setup(0.0, x0_, n, h);
  const std::vector<double> z = RandomPoint(tr, 5);
  tr.SetPoint(z.data());
  const CentroidalModel& model = problem_.model;
  double expected = 0.0;
  NodeKinematics kin;
  NodeWorkspace ws;
  for (int k = 0; k < n; ++k) {
    const StateVector x = StrideTranscription::StateOf(z.data(), k);
    const InputVector u = StrideTranscription::InputOf(z.data(), k);
    model.CalcKinematics(x, u, false, &kin);
    expected += h * CalcRunningCost(problem_, {tr.params(k), x, u, kin}, &ws);
  }
  const StateVector xn = StrideTranscription::StateOf(z.data(), n);
  const InputVector zero = InputVector::Zero();
  model.CalcKinematics(xn, zero, false, &kin);
  expected += CalcFinalCost(problem_, {tr.params(n), xn, zero, kin});
  EXPECT_NEAR(tr.CalcCost(), expected, 1e-9 * std::abs(expected));
  // Only the dynamics and the equalities remain as constraints; no bounds besides x_0.
  std::vector<double> zl(z.size()), zu(z.size()), gl(static_cast<std::size_t>(tr.num_constraints())),
      gu(gl.size());
  tr.GetBounds(zl.data(), zu.data(), gl.data(), gu.data());
  EXPECT_TRUE(std::all_of(gu.begin(), gu.end(), [](double v) { return v == 0.0; }));
  EXPECT_TRUE(std::all_of(zu.begin() + kStateDim, zu.end(),
                          [](double v) { return v >= StrideTranscription::kInfinity; }));
}

// The sparse lower-triangle Hessian as a dense symmetric matrix.
Eigen::MatrixXd DenseHessian(StrideTranscription* tr, const std::vector<double>& z, double obj_factor,
                             const std::vector<double>& lambda) {
  const int nnz = tr->num_hessian_nonzeros();
  std::vector<int> rows(static_cast<std::size_t>(nnz)), cols(static_cast<std::size_t>(nnz));
  std::vector<double> values(static_cast<std::size_t>(nnz));
  tr->GetHessianStructure(rows.data(), cols.data());
  tr->SetPoint(z.data());
  tr->CalcHessian(obj_factor, lambda.data(), values.data());
  const int nv = tr->num_variables();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv, nv);
  for (std::size_t e = 0; e < values.size(); ++e) {
    EXPECT_GE(rows[e], cols[e]) << "not the lower triangle";
    H(rows[e], cols[e]) += values[e];
    if (rows[e] != cols[e]) H(cols[e], rows[e]) += values[e];
  }
  return H;
}

// Central differences of the gradient of obj_factor f + lambda' g.
Eigen::MatrixXd NumericLagrangianHessian(StrideTranscription* tr, const std::vector<double>& z,
                                         double obj_factor, const std::vector<double>& lambda) {
  const int nv = tr->num_variables();
  const int nnz = tr->num_jacobian_nonzeros();
  std::vector<int> rows(static_cast<std::size_t>(nnz)), cols(static_cast<std::size_t>(nnz));
  tr->GetJacobianStructure(rows.data(), cols.data());
  const auto gradient = [&](const std::vector<double>& at) {
    Eigen::VectorXd grad(nv);
    std::vector<double> jac(static_cast<std::size_t>(nnz));
    tr->SetPoint(at.data());
    tr->CalcCostGradient(grad.data());
    tr->CalcConstraintJacobian(jac.data());
    grad *= obj_factor;
    for (std::size_t e = 0; e < jac.size(); ++e) grad(cols[e]) += jac[e] * lambda[static_cast<std::size_t>(rows[e])];
    return grad;
  };
  Eigen::MatrixXd H(nv, nv);
  for (int i = 0; i < nv; ++i) {
    const double step = 1e-5 * std::max(1.0, std::abs(z[static_cast<std::size_t>(i)]));
    std::vector<double> zp = z, zm = z;
    zp[static_cast<std::size_t>(i)] += step;
    zm[static_cast<std::size_t>(i)] -= step;
    H.col(i) = (gradient(zp) - gradient(zm)) / (2.0 * step);
  }
  return H;
}

TEST_F(ToTranscriptionTest, ExactHessianMatchesDifferencesOfTheLagrangianGradient) {
  StrideTranscription tr(problem_, InequalityTreatment{}, TranscriptionHessian::kExact);
  tr.Setup(0.0, x0_, 8, 0.1);
  const std::vector<double> z = RandomPoint(tr, 6);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> lambda(static_cast<std::size_t>(tr.num_constraints()));
  for (double& l : lambda) l = uni(rng);
  const Eigen::MatrixXd H = DenseHessian(&tr, z, 0.7, lambda);
  const Eigen::MatrixXd H_fd = NumericLagrangianHessian(&tr, z, 0.7, lambda);
  // x_0 is fixed: its rows and columns do not matter to a solver.
  const int nv = tr.num_variables() - kStateDim;
  const Eigen::MatrixXd error = (H - H_fd).bottomRightCorner(nv, nv);
  Eigen::Index r = 0, c = 0;
  const double max_error = error.cwiseAbs().maxCoeff(&r, &c);
  EXPECT_LT(max_error / std::max(1.0, H_fd.cwiseAbs().maxCoeff()), 1e-5)
      << "at (" << r + kStateDim << ", " << c + kStateDim << "): " << H(r + kStateDim, c + kStateDim)
      << " vs " << H_fd(r + kStateDim, c + kStateDim);
}

TEST_F(ToTranscriptionTest, GaussNewtonHessianIsExactForQuadraticCosts) {
  // With only the state and input tracking (quadratic) and no soft barriers, the Gauss-Newton
  // Hessian is the cost's exact one.
  problem_.FindCost(term_names::kFootPositionTracking)->activity().SetEnabled(false);
  problem_.FindCost(term_names::kFootVelocityTracking)->activity().SetEnabled(false);
  StrideTranscription tr(problem_, InequalityTreatment{}, TranscriptionHessian::kGaussNewton);
  tr.Setup(0.0, x0_, 4, 0.1);
  const std::vector<double> z = RandomPoint(tr, 6);
  const std::vector<double> no_multipliers(static_cast<std::size_t>(tr.num_constraints()), 0.0);
  const Eigen::MatrixXd H = DenseHessian(&tr, z, 2.0, no_multipliers);
  const Eigen::MatrixXd H_fd = NumericLagrangianHessian(&tr, z, 2.0, no_multipliers);
  EXPECT_LT((H - H_fd).cwiseAbs().maxCoeff() / std::max(1.0, H_fd.cwiseAbs().maxCoeff()), 1e-6);
}

TEST_F(ToTranscriptionTest, JointLimitsAndForceLimitsBecomeBounds) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  const int n = 8;
  tr.Setup(0.0, x0_, n, 0.1);
  std::vector<double> zl(static_cast<std::size_t>(tr.num_variables())), zu(zl.size());
  std::vector<double> gl(static_cast<std::size_t>(tr.num_constraints())), gu(gl.size());
  tr.GetBounds(zl.data(), zu.data(), gl.data(), gu.data());
  const model::RobotModel& robot = testing::Aliengo();
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j < 12; ++j) {
      const auto i = static_cast<std::size_t>(StrideTranscription::StateOffset(k) + idx::kJoints + j);
      if (k == 0) {
        EXPECT_EQ(zl[i], zu[i]) << "x_0 is fixed";
        continue;
      }
      EXPECT_DOUBLE_EQ(zl[i], robot.joint_limits(j).lower) << "node " << k << " joint " << j;
      EXPECT_DOUBLE_EQ(zu[i], robot.joint_limits(j).upper) << "node " << k << " joint " << j;
    }
    if (k == n) break;
    for (int j = 0; j < 12; ++j) {
      const auto i = static_cast<std::size_t>(StrideTranscription::InputOffset(k) + idx::kJointVelocities + j);
      EXPECT_DOUBLE_EQ(zu[i], robot.joint_limits(j).velocity);
      EXPECT_DOUBLE_EQ(zl[i], -robot.joint_limits(j).velocity);
    }
    // The upper normal-force limit of stance feet on flat ground is a bound on f_z.
    const NodeParams& p = tr.params(k);
    for (int leg = 0; leg < 4; ++leg) {
      const auto i = static_cast<std::size_t>(StrideTranscription::InputOffset(k) + idx::Force(leg) + 2);
      const double expected = p.contact[static_cast<std::size_t>(leg)] ? 400.0 : StrideTranscription::kInfinity;
      EXPECT_DOUBLE_EQ(zu[i], expected) << "node " << k << " leg " << leg;
    }
  }
}

TEST_F(ToTranscriptionTest, InequalityRowsAreTheFrictionConesAndFootPlacements) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  const int n = 8;
  tr.Setup(0.0, x0_, n, 0.1);
  std::vector<double> zl(static_cast<std::size_t>(tr.num_variables())), zu(zl.size());
  std::vector<double> gl(static_cast<std::size_t>(tr.num_constraints())), gu(gl.size());
  tr.GetBounds(zl.data(), zu.data(), gl.data(), gu.data());
  int expected_inequalities = 0;
  int expected_equalities = 0;
  for (int k = 0; k <= n; ++k) {
    const NodeParams& p = tr.params(k);
    int stance = 0, with_region = 0;
    for (std::size_t l = 0; l < 4; ++l) {
      stance += p.contact[l] ? 1 : 0;
      with_region += (p.contact[l] && p.has_region[l]) ? 1 : 0;
    }
    // Friction cones need the input (not at x_N); foot placements need a movable state (not x_0).
    if (k < n) expected_inequalities += stance;
    if (k > 0) expected_inequalities += 4 * with_region;
    if (k < n) expected_equalities += kStateDim + 3 * 4 + (4 - stance);
  }
  const auto inequalities = std::count_if(gu.begin(), gu.end(), [](double v) { return v > 0.0; });
  EXPECT_EQ(inequalities, expected_inequalities);
  EXPECT_EQ(static_cast<int>(gu.size()) - inequalities, expected_equalities);
}

TEST_F(ToTranscriptionTest, PatternsOfANodeKindHoldForOtherRegions) {
  // The first Setup learns the patterns of each kind of node with axis-aligned regions; the
  // second reuses them with rotated regions, whose rows have more non-zeros. The Jacobian must
  // still be complete.
  StrideTranscription tr(problem_, InequalityTreatment{});
  tr.Setup(0.0, x0_, 8, 0.1);
  const int kinds = tr.num_node_kinds();
  for (int j = 0; j < problem_.plan.schedule.num_swings(); ++j) {
    TouchdownTarget& td = problem_.plan.touchdowns[static_cast<std::size_t>(j)];
    const Eigen::Rotation2Dd rot(0.5);
    for (int i = 0; i < 4; ++i) {
      const Vector2 n = rot * td.region.A.row(i).head<2>().transpose();
      td.region.A.row(i) << n.x(), n.y(), 0.0;
      td.region.b(i) = 0.05 - n.dot(td.p_WF.head<2>());
    }
  }
  tr.Setup(0.0, x0_, 8, 0.1);
  EXPECT_EQ(tr.num_node_kinds(), kinds);
  const std::vector<double> z = RandomPoint(tr, 9);
  const Eigen::MatrixXd J = DenseJacobian(&tr, z);
  Eigen::MatrixXd J_fd(J.rows(), J.cols());
  constexpr double kStep = 1e-6;
  for (int i = 0; i < tr.num_variables(); ++i) {
    std::vector<double> zp = z, zm = z;
    zp[static_cast<std::size_t>(i)] += kStep;
    zm[static_cast<std::size_t>(i)] -= kStep;
    J_fd.col(i) = (Constraints(&tr, zp) - Constraints(&tr, zm)) / (2.0 * kStep);
  }
  EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff() / std::max(1.0, J_fd.cwiseAbs().maxCoeff()), 1e-6);
}

TEST_F(ToTranscriptionTest, DescribesConstraintRows) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  tr.Setup(0.0, x0_, 8, 0.1);
  EXPECT_EQ(tr.DescribeConstraint(3), "node 0 (t = 0 s) dynamics row 3");
  EXPECT_EQ(tr.DescribeConstraint(kStateDim), "node 0 (t = 0 s) stance_foot_velocity row 0");
  EXPECT_EQ(tr.DescribeConstraint(tr.num_constraints()),
            "row " + std::to_string(tr.num_constraints()) + " (not a row of this NLP)");
}

TEST_F(ToTranscriptionTest, SetupRefusesBadSizes) {
  StrideTranscription tr(problem_, InequalityTreatment{});
  try {
    tr.Setup(0.0, x0_, 4, -0.1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("interval -0.1 s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tr.Setup(0.0, x0_, 0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace surefoot::mpc
