// Every analytic derivative of mpc/ocp against central finite differences: leg kinematics, the
// centroidal flow map, the foot kinematics, each cost term, each constraint term and each
// barrier approximation.

#include <functional>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "mpc/ocp/problem.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

using testing::AliengoCentroidal;

constexpr double kStep = 1e-6;

// Central differences of g: R^n -> R^m at z.
template <int M, int N>
Eigen::Matrix<double, M, N> NumericJacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const Eigen::Matrix<double, N, 1>&)>& g,
    const Eigen::Matrix<double, N, 1>& z) {
  Eigen::Matrix<double, M, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> zp = z, zm = z;
    zp(i) += kStep;
    zm(i) -= kStep;
    J.col(i) = (g(zp) - g(zm)) / (2.0 * kStep);
  }
  return J;
}

class OcpDerivativesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    x_ = testing::NominalStandingState();
    for (int i = 0; i < kStateDim; ++i) x_(i) += 0.1 * uni(rng);
    for (int i = 0; i < kInputDim; ++i) u_(i) = uni(rng);
    for (int leg = 0; leg < 4; ++leg) {
      u_.segment<3>(idx::Force(leg)) = Vector3(10.0 * uni(rng), 10.0 * uni(rng), 60.0 + 10.0 * uni(rng));
    }
    // A node where FR swings, FL probes with regions on, the support polygon of the other legs on.
    const CentroidalModel& m = AliengoCentroidal();
    m.CalcKinematics(x_, u_, false, &kin_);
    params_.t = 0.3;
    params_.contact = {false, true, true, true};
    params_.x_ref = testing::NominalStandingState();
    for (int i = 0; i < kInputDim; ++i) params_.u_ref(i) = 0.5 * uni(rng);
    for (std::size_t l = 0; l < 4; ++l) {
      params_.p_WF_ref[l] = kin_.p_WF[l] + Vector3(0.02, -0.01, 0.03);
      params_.v_WF_ref[l] = Vector3(0.1, 0.0, 0.2);
      params_.normal_W[l] = Vector3(0.1, -0.2, 1.0).normalized();
      params_.has_region[l] = true;
      params_.region[l].A << 1, 0, 0.1, -1, 0, 0.2, 0, 1, 0, 0, -1, 0.3;
      params_.region[l].b = Vector4(0.1, 0.12, 0.08, 0.09) - params_.region[l].A * kin_.p_WF[l];
    }
    params_.support_polygon_excluded_leg = 1;
    params_.probing_force_leg = 1;
    params_.f_probe_W = Vector3(5.0, -3.0, 90.0);
  }

  // Value of a constraint term at (x, u), with fresh kinematics.
  Eigen::Matrix<double, 24, 1> ConstraintAt(const ConstraintTerm& term, const StateVector& x,
                                            const InputVector& u) const {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x, u, false, &kin);
    ConstraintValues out;
    term.Calc({params_, x, u, kin}, false, &out);
    Eigen::Matrix<double, 24, 1> v = Eigen::Matrix<double, 24, 1>::Zero();
    v.head(out.rows) = out.value.head(out.rows);
    return v;
  }

  void ExpectConstraintJacobians(const ConstraintTerm& term) const {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x_, u_, true, &kin);
    ConstraintValues out;
    term.Calc({params_, x_, u_, kin}, true, &out);
    ASSERT_EQ(out.rows, term.CalcNumRows(params_)) << term.name();
    ASSERT_GT(out.rows, 0) << term.name() << " is inactive at the test node";
    const auto gx = [&](const StateVector& x) { return ConstraintAt(term, x, u_); };
    const auto gu = [&](const InputVector& u) { return ConstraintAt(term, x_, u); };
    const Eigen::Matrix<double, 24, 24> Jx = NumericJacobian<24, 24>(gx, x_);
    const Eigen::Matrix<double, 24, 24> Ju = NumericJacobian<24, 24>(gu, u_);
    const int n = out.rows;
    EXPECT_LT((out.dhdx.topRows(n) - Jx.topRows(n)).cwiseAbs().maxCoeff(), 1e-5) << term.name();
    EXPECT_LT((out.dhdu.topRows(n) - Ju.topRows(n)).cwiseAbs().maxCoeff(), 1e-5) << term.name();
  }

  double CostAt(const CostTerm& term, const StateVector& x, const InputVector& u) const {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x, u, false, &kin);
    return term.CalcValue({params_, x, u, kin});
  }

  void ExpectCostGradient(const CostTerm& term) const {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x_, u_, true, &kin);
    CostApproximation approx;
    approx.SetZero();
    term.AddQuadraticApproximation({params_, x_, u_, kin}, 1.0, &approx);
    EXPECT_NEAR(approx.value, CostAt(term, x_, u_), 1e-9) << term.name();
    using V1 = Eigen::Matrix<double, 1, 1>;
    const auto fx = [&](const StateVector& x) { return V1(CostAt(term, x, u_)); };
    const auto fu = [&](const InputVector& u) { return V1(CostAt(term, x_, u)); };
    const Eigen::Matrix<double, 1, 24> gx = NumericJacobian<1, 24>(fx, x_);
    const Eigen::Matrix<double, 1, 24> gu = NumericJacobian<1, 24>(fu, u_);
    const double scale = 1.0 + approx.dfdx.cwiseAbs().maxCoeff() + approx.dfdu.cwiseAbs().maxCoeff();
    EXPECT_LT((approx.dfdx.transpose() - gx).cwiseAbs().maxCoeff(), 1e-6 * scale) << term.name();
    EXPECT_LT((approx.dfdu.transpose() - gu).cwiseAbs().maxCoeff(), 1e-6 * scale) << term.name();
  }

  StateVector x_;
  InputVector u_;
  NodeKinematics kin_;
  NodeParams params_;
};

TEST_F(OcpDerivativesTest, LegKinematicsMatchTheModel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-0.5, 0.5);
  for (int leg = 0; leg < 4; ++leg) {
    for (int trial = 0; trial < 5; ++trial) {
      const Vector3 q = model::NominalStanceJoints().segment<3>(3 * leg) +
                        Vector3(uni(rng), uni(rng), uni(rng));
      Vector3 p;
      Matrix3 J;
      AliengoCentroidal().leg(leg).Calc(q, &p, &J);
      EXPECT_LT((p - model::CalcLegFootPosition(testing::Aliengo(), leg, q)).norm(), 1e-12);
      EXPECT_LT((J - model::CalcLegJacobian(testing::Aliengo(), leg, q)).norm(), 1e-12);
    }
  }
}

TEST_F(OcpDerivativesTest, LegJacobianRateMatchesFiniteDifferences) {
  const Vector3 q(0.1, 0.8, -1.4), v(0.7, -1.2, 2.0);
  for (int leg = 0; leg < 4; ++leg) {
    Vector3 p;
    Matrix3 J, dJv;
    AliengoCentroidal().leg(leg).Calc(q, v, &p, &J, &dJv);
    const auto Jv = [&](const Vector3& qq) {
      Vector3 pp;
      Matrix3 JJ;
      AliengoCentroidal().leg(leg).Calc(qq, &pp, &JJ);
      return Vector3(JJ * v);
    };
    const Matrix3 num = NumericJacobian<3, 3>(Jv, q);
    EXPECT_LT((dJv - num).cwiseAbs().maxCoeff(), 1e-7) << "leg " << leg;
  }
}

TEST_F(OcpDerivativesTest, CompositeInertiaMatchesCentroidalMomentumMatrix) {
  model::RobotData data(testing::Aliengo());
  model::Configuration config;
  config.q = model::NominalStanceJoints();
  model::CalcForwardKinematics(testing::Aliengo(), config, &data);
  const model::Matrix6x18& A_G = model::CalcCentroidalMomentumMatrix(testing::Aliengo(), config, &data);
  const CentroidalModel& m = AliengoCentroidal();
  EXPECT_LT((data.p_WCm - m.p_BCm()).norm(), 1e-12);
  EXPECT_LT((A_G.block<3, 3>(3, 3) - m.I_B()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(m.mass(), testing::Aliengo().total_mass(), 1e-12);
}

TEST_F(OcpDerivativesTest, FlowMapDerivativesMatchFiniteDifferences) {
  const CentroidalModel& m = AliengoCentroidal();
  NodeKinematics kin;
  m.CalcKinematics(x_, u_, true, &kin);
  StateMatrix A;
  StateInputMatrix B;
  m.CalcFlowMapDerivatives(x_, u_, kin, &A, &B);
  const auto fx = [&](const StateVector& x) {
    NodeKinematics k;
    m.CalcKinematics(x, u_, false, &k);
    return m.CalcFlowMap(u_, k);
  };
  const auto fu = [&](const InputVector& u) {
    NodeKinematics k;
    m.CalcKinematics(x_, u, false, &k);
    return m.CalcFlowMap(u, k);
  };
  EXPECT_LT((A - NumericJacobian<24, 24>(fx, x_)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((B - NumericJacobian<24, 24>(fu, u_)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(OcpDerivativesTest, FootKinematicsDerivativesMatchFiniteDifferences) {
  const CentroidalModel& m = AliengoCentroidal();
  NodeKinematics kin;
  m.CalcKinematics(x_, u_, true, &kin);
  for (std::size_t l = 0; l < 4; ++l) {
    const auto px = [&](const StateVector& x) {
      NodeKinematics k;
      m.CalcKinematics(x, u_, false, &k);
      return k.p_WF[l];
    };
    const auto vx = [&](const StateVector& x) {
      NodeKinematics k;
      m.CalcKinematics(x, u_, false, &k);
      return k.v_WF[l];
    };
    const auto vu = [&](const InputVector& u) {
      NodeKinematics k;
      m.CalcKinematics(x_, u, false, &k);
      return k.v_WF[l];
    };
    EXPECT_LT((kin.dp_WF_dx[l] - NumericJacobian<3, 24>(px, x_)).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((kin.dv_WF_dx[l] - NumericJacobian<3, 24>(vx, x_)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((kin.dv_WF_du[l] - NumericJacobian<3, 24>(vu, u_)).cwiseAbs().maxCoeff(), 1e-7);
  }
  const auto rx = [&](const StateVector& x) {
    NodeKinematics k;
    m.CalcKinematics(x, u_, false, &k);
    return k.r_com;
  };
  EXPECT_LT((kin.dr_com_dx - NumericJacobian<3, 24>(rx, x_)).cwiseAbs().maxCoeff(), 1e-7);
}

TEST_F(OcpDerivativesTest, FootVelocityIsTheRateOfFootPositionAlongTheFlow) {
  const CentroidalModel& m = AliengoCentroidal();
  NodeKinematics kin;
  m.CalcKinematics(x_, u_, false, &kin);
  const StateVector f = m.CalcFlowMap(u_, kin);
  NodeKinematics kp, km;
  m.CalcKinematics(x_ + kStep * f, u_, false, &kp);
  m.CalcKinematics(x_ - kStep * f, u_, false, &km);
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_LT(((kp.p_WF[l] - km.p_WF[l]) / (2.0 * kStep) - kin.v_WF[l]).norm(), 1e-6);
  }
}

TEST_F(OcpDerivativesTest, EveryCostTermGradientMatchesFiniteDifferences) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  ASSERT_EQ(p.costs.size(), 4u);
  for (const auto& c : p.costs) ExpectCostGradient(*c);
  for (const auto& c : p.final_costs) ExpectCostGradient(*c);
}

TEST_F(OcpDerivativesTest, EveryConstraintJacobianMatchesFiniteDifferences) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  ASSERT_EQ(p.equalities.size(), 3u);
  ASSERT_EQ(p.inequalities.size(), 7u);
  for (const auto& e : p.equalities) ExpectConstraintJacobians(*e);
  for (const auto& s : p.inequalities) ExpectConstraintJacobians(*s.term);
}

TEST_F(OcpDerivativesTest, StanceConstraintsApplyOnlyToStanceFeet) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  EXPECT_EQ(p.FindEquality(term_names::kStanceFootVelocity)->CalcNumRows(params_), 9);
  EXPECT_EQ(p.FindEquality(term_names::kSwingZeroForce)->CalcNumRows(params_), 3);
  EXPECT_EQ(p.FindEquality(term_names::kSwingNormalVelocity)->CalcNumRows(params_), 1);
  EXPECT_EQ(p.FindInequality(term_names::kFrictionCone)->CalcNumRows(params_), 3);
  EXPECT_EQ(p.FindInequality(term_names::kFootPlacement)->CalcNumRows(params_), 12);
}

TEST_F(OcpDerivativesTest, EveryBarrierGradientMatchesFiniteDifferences) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  for (const auto& s : p.inequalities) {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x_, u_, true, &kin);
    ConstraintValues scratch;
    CostApproximation approx;
    approx.SetZero();
    s.term->AddBarrierApproximation({params_, x_, u_, kin}, s.barrier, 0.5, &scratch, &approx);
    const auto value = [&](const StateVector& x, const InputVector& u) {
      NodeKinematics k;
      AliengoCentroidal().CalcKinematics(x, u, false, &k);
      ConstraintValues sc;
      return Eigen::Matrix<double, 1, 1>(s.term->CalcBarrierValue({params_, x, u, k}, s.barrier, 0.5, &sc));
    };
    EXPECT_NEAR(approx.value, value(x_, u_)(0), 1e-9) << s.term->name();
    const Eigen::Matrix<double, 1, 24> gx = NumericJacobian<1, 24>(
        [&](const StateVector& x) { return value(x, u_); }, x_);
    const Eigen::Matrix<double, 1, 24> gu = NumericJacobian<1, 24>(
        [&](const InputVector& u) { return value(x_, u); }, u_);
    const double scale = 1.0 + approx.dfdx.cwiseAbs().maxCoeff() + approx.dfdu.cwiseAbs().maxCoeff();
    EXPECT_LT((approx.dfdx.transpose() - gx).cwiseAbs().maxCoeff(), 1e-6 * scale) << s.term->name();
    EXPECT_LT((approx.dfdu.transpose() - gu).cwiseAbs().maxCoeff(), 1e-6 * scale) << s.term->name();
    // Gauss-Newton Hessian of a convex barrier: symmetric positive semidefinite.
    Eigen::Matrix<double, 48, 48> H;
    H << approx.dfdxx, approx.dfdux.transpose(), approx.dfdux, approx.dfduu;
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-9) << s.term->name();
    using EigenSolver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 48, 48>>;
    EXPECT_GT(EigenSolver(H).eigenvalues().minCoeff(), -1e-9) << s.term->name();
  }
}

// The terms whose Hessians are assembled block by block (for speed) against a dense form: the foot
// velocity cost's Gauss-Newton Hessian is J'J of the full Jacobians; the friction cone's and the
// force limit's barrier Hessians (input-only terms) are their exact Hessians, so differences of
// their gradients.
TEST_F(OcpDerivativesTest, BlockwiseHessiansMatchTheirDenseForms) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  NodeKinematics kin;
  AliengoCentroidal().CalcKinematics(x_, u_, true, &kin);
  const CostTerm& velocity = *p.FindCost(term_names::kFootVelocityTracking);
  CostApproximation approx;
  approx.SetZero();
  velocity.AddQuadraticApproximation({params_, x_, u_, kin}, 0.7, &approx);
  Eigen::Matrix<double, 48, 48> H = Eigen::Matrix<double, 48, 48>::Zero();
  for (std::size_t l = 0; l < 4; ++l) {
    Eigen::Matrix<double, 3, 48> J;
    J << kin.dv_WF_dx[l], kin.dv_WF_du[l];
    H.noalias() += 0.7 * 5.0 * J.transpose() * J;  // w_foot_velocity of TestMpcConfig
  }
  EXPECT_LT((approx.dfdxx - H.topLeftCorner<24, 24>()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((approx.dfdux - H.bottomLeftCorner<24, 24>()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((approx.dfduu - H.bottomRightCorner<24, 24>()).cwiseAbs().maxCoeff(), 1e-9);

  for (const auto name : {term_names::kFrictionCone, term_names::kContactForceLimits}) {
    const ConstraintTerm& term = *p.FindInequality(name);
    const RelaxedBarrier* barrier = nullptr;
    for (const auto& s : p.inequalities) {
      if (s.term.get() == &term) barrier = &s.barrier;
    }
    ASSERT_NE(barrier, nullptr);
    const auto gradient = [&](const InputVector& u) {
      NodeKinematics k;
      AliengoCentroidal().CalcKinematics(x_, u, true, &k);
      ConstraintValues scratch;
      CostApproximation a;
      a.SetZero();
      term.AddBarrierApproximation({params_, x_, u, k}, *barrier, 0.5, &scratch, &a);
      return InputVector(a.dfdu);
    };
    ConstraintValues scratch;
    CostApproximation a;
    a.SetZero();
    term.AddBarrierApproximation({params_, x_, u_, kin}, *barrier, 0.5, &scratch, &a);
    const Eigen::Matrix<double, 24, 24> numeric = NumericJacobian<24, 24>(gradient, u_);
    const double scale = 1.0 + a.dfduu.cwiseAbs().maxCoeff();
    EXPECT_LT((a.dfduu - numeric).cwiseAbs().maxCoeff(), 1e-5 * scale) << name;
    EXPECT_TRUE(a.dfdxx.isZero(0.0)) << name;
    EXPECT_TRUE(a.dfdux.isZero(0.0)) << name;
  }
}

TEST(RelaxedBarrierTest, DerivativesMatchFiniteDifferencesOnBothBranches) {
  const RelaxedBarrier b(config::BarrierParams{0.7, 0.2});
  for (double h : {-1.0, 0.05, 0.19, 0.21, 3.0}) {
    const double d1 = (b.Value(h + kStep) - b.Value(h - kStep)) / (2.0 * kStep);
    const double d2 = (b.Derivative(h + kStep) - b.Derivative(h - kStep)) / (2.0 * kStep);
    EXPECT_NEAR(b.Derivative(h), d1, 1e-6) << h;
    EXPECT_NEAR(b.SecondDerivative(h), d2, 1e-5) << h;
  }
  // C1 at the switch h = delta.
  EXPECT_NEAR(b.Value(0.2 - 1e-12), b.Value(0.2 + 1e-12), 1e-9);
  EXPECT_NEAR(b.Derivative(0.2 - 1e-12), b.Derivative(0.2 + 1e-12), 1e-9);
}

}  // namespace
}  // namespace surefoot::mpc
