// The SQP MPC on the Aliengo problem: standing, the crawl, the paper's Fig. 7 trade-off, warm
// start, failure status and the policy.

#include <cmath>

#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

using testing::AliengoCentroidal;

// Standing with the feet moved (by IK) so that the CoM is `offset` m from their centroid towards
// the RL foot (0: over the centroid, where equal forces balance the robot).
StateVector StandingStateWithComOffset(double offset) {
  StateVector x = testing::NominalStandingState();
  NodeKinematics kin;
  AliengoCentroidal().CalcKinematics(x, InputVector::Zero(), false, &kin);
  Vector3 centroid = Vector3::Zero();
  for (const Vector3& p : kin.p_WF) centroid += 0.25 * p;
  Vector3 toward_rl = kin.p_WF[3] - centroid;
  toward_rl.z() = 0.0;
  const Vector3 shift = Vector3(centroid.x() - kin.r_com.x(), centroid.y() - kin.r_com.y(), 0.0) +
                        offset * toward_rl.normalized();
  for (int leg = 0; leg < 4; ++leg) {
    Vector3 q;
    model::SolveLegInverseKinematics(testing::Aliengo(), leg,
                                     kin.p_BF[static_cast<std::size_t>(leg)] - shift, &q);
    x.segment<3>(idx::LegJoints(leg)) = q;
  }
  return x;
}

StateVector CentredStandingState() { return StandingStateWithComOffset(0.0); }

// A crawl from x0 at t = 0 towards 10 cm ahead, with the default gait.
Plan CrawlForward(const StateVector& x0) {
  CrawlRequest request;
  request.base_displacement_B = Vector3(0.1, 0.0, 0.0);
  return MakeCrawlPlan(AliengoCentroidal(), x0, 0.0, config::GaitConfig{}, request);
}

SqpSettings ConvergedSettings() {
  SqpSettings s;
  s.iterations = 30;
  s.stop_at_convergence = true;
  return s;
}

// Friction-cone margin mu_c f_n - |f_t| about the vertical.
double ConeMargin(const Vector3& f, double mu_c) { return mu_c * f.z() - f.head<2>().norm(); }

class SqpSolverTest : public ::testing::Test {
 protected:
  SqpSolverTest() : problem_(MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig())) {}
  config::MpcConfig mpc_ = testing::TestMpcConfig();
  OptimalControlProblem problem_;
};

TEST_F(SqpSolverTest, SixtySevenStagesForTheHorizonOfThePaper) {
  const SqpSolver solver(problem_, mpc_, SqpSettings{});
  EXPECT_EQ(solver.num_stages(), 67);
  EXPECT_NEAR(solver.stage_duration() * 67, 1.0, 1e-12);
}

TEST_F(SqpSolverTest, StandingSharesTheWeightEquallyAmongTheFeet) {
  const StateVector x0 = CentredStandingState();
  problem_.plan = MakeStandingPlan(AliengoCentroidal(), x0, 0.0);
  SqpSolver solver(problem_, mpc_, ConvergedSettings());
  const SqpStatus status = solver.Solve(0.0, x0);
  ASSERT_TRUE(IsUsable(status)) << ToString(status);
  const double mg = AliengoCentroidal().mass() * 9.81;
  for (double t : {0.0, 0.5}) {
    const InputVector u = solver.policy().CalcInput(t);
    for (int leg = 0; leg < 4; ++leg) {
      const Vector3 f = u.segment<3>(idx::Force(leg));
      // Within 0.5 N: the barriers' interior pull (joints towards mid-range) moves the base a
      // little over the horizon.
      EXPECT_NEAR(f.z(), mg / 4.0, 0.5) << "leg " << leg << " t " << t;
      EXPECT_NEAR(f.head<2>().norm(), 0.0, 0.05) << "leg " << leg << " t " << t;
    }
  }
  EXPECT_LT(solver.info().constraint_violation, 1e-6);
}

TEST_F(SqpSolverTest, CrawlKeepsTheComOverTheSupportTriangleAndForcesInTheirCones) {
  StateVector x = CentredStandingState();
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 0;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  problem_.plan = MakeCrawlPlan(AliengoCentroidal(), x, 0.0, gait, request);
  SqpSettings settings;
  settings.iterations = 1;  // real-time iterations, as on the robot
  SqpSolver solver(problem_, mpc_, settings);
  SqpSettings first = ConvergedSettings();
  SqpSolver warm_up(problem_, mpc_, first);
  ASSERT_TRUE(IsUsable(warm_up.Solve(0.0, x)));
  // Closed loop on the model: the MPC at 100 Hz, the state following its own plan.
  double min_distance = 1.0, min_cone = 1e9;
  int swing_samples = 0;
  const double dt = 0.01;
  for (int step = 0; step < 400; ++step) {
    const double t = step * dt;
    const SqpStatus status = solver.Solve(t, x);
    ASSERT_TRUE(IsUsable(status)) << ToString(status) << " at t = " << t;
    const InputVector u = solver.policy().CalcInput(t);
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(x, u, false, &kin);
    const ContactFlags c = problem_.plan.schedule.ContactsAt(t);
    for (int leg = 0; leg < 4; ++leg) {
      if (!c[static_cast<std::size_t>(leg)]) {
        min_distance = std::min(min_distance, CalcSupportPolygonDistance(kin, leg));
        ++swing_samples;
      } else {
        min_cone = std::min(min_cone, ConeMargin(u.segment<3>(idx::Force(leg)), mpc_.friction_coefficient));
      }
    }
    x = solver.policy().CalcState(t + dt);
  }
  EXPECT_EQ(swing_samples, 200);
  EXPECT_GT(min_distance, 0.0) << "CoM left the support triangle during a swing";
  EXPECT_GT(min_cone, 0.0) << "a force left its friction cone";
  // It walked: the base reached the target.
  EXPECT_NEAR(x(idx::kBasePosition), CentredStandingState()(idx::kBasePosition) + 0.1, 0.02);
}

// FR swings on [0.5, 1.0) s; from t = 0.3 s the converged 67-stage horizon lands it and keeps
// every stance foot on the ground (without the position feedback of the foot velocity
// constraints, kFootPositionErrorGain, it lands 3 mm high).
TEST_F(SqpSolverTest, CrawlLandsTheSwingFootOnTheGround) {
  const StateVector x0 = CentredStandingState();
  config::GaitConfig gait;
  CrawlRequest request;
  request.first_leg = 0;
  request.base_displacement_B = Vector3(gait.target_distance_m, 0.0, 0.0);
  problem_.plan = MakeCrawlPlan(AliengoCentroidal(), x0, 0.0, gait, request);
  SqpSolver solver(problem_, mpc_, ConvergedSettings());
  ASSERT_TRUE(IsUsable(solver.Solve(0.3, x0)));
  const Policy& policy = solver.policy();
  ASSERT_LT(policy.start_time(), problem_.plan.schedule.swing(0).t_liftoff);
  ASSERT_GT(policy.end_time(), problem_.plan.schedule.swing(0).t_touchdown + 0.1);
  EXPECT_LT(testing::CalcMaxStanceFootHeightError(problem_.plan, policy.times(), policy.states()),
            0.003);
}

// The paper's Fig. 7: probing at FR with half the weight, more than the other three legs can
// balance with the CoM inside their triangle. Closed loop on the model (MPC at 100 Hz, one
// real-time iteration per call) from a stance with the CoM 6 cm inside that triangle.
struct ProbingOutcome {
  double mean_com_distance = 0.0;  // to the polygon of the non-probing legs while probing, m
  double mean_tracking_error = 0.0;  // |f - f^p| of the probing foot while probing, N
};

ProbingOutcome RunProbing(OptimalControlProblem* problem, const config::MpcConfig& mpc,
                          bool support_polygon) {
  StateVector x = StandingStateWithComOffset(0.07);
  problem->plan = MakeStandingPlan(AliengoCentroidal(), x, 0.0);
  const double mg = AliengoCentroidal().mass() * 9.81;
  ProbingSpec& probing = problem->plan.probing;
  probing.leg = 0;
  probing.support_polygon_begin = 0.0;
  probing.support_polygon_end = 100.0;
  probing.forces[0] = {0.3, 100.0, Vector3(0.0, 0.0, 0.5 * mg)};
  probing.num_forces = 1;
  problem->FindInequality(term_names::kSupportPolygon)->activity().SetEnabled(support_polygon);
  SqpSettings settings;
  settings.iterations = 1;
  SqpSolver solver(*problem, mpc, settings);
  ProbingOutcome out;
  int samples = 0;
  for (int step = 0; step < 300; ++step) {
    const double t = 0.01 * step;
    EXPECT_TRUE(IsUsable(solver.Solve(t, x))) << "t = " << t;
    const InputVector u = solver.policy().CalcInput(t);
    if (t >= 1.0) {
      NodeKinematics kin;
      AliengoCentroidal().CalcKinematics(x, u, false, &kin);
      out.mean_com_distance += CalcSupportPolygonDistance(kin, 0);
      out.mean_tracking_error += (u.segment<3>(idx::Force(0)) - probing.forces[0].f_W).norm();
      ++samples;
    }
    x = solver.policy().CalcState(t + 0.01);
  }
  out.mean_com_distance /= samples;
  out.mean_tracking_error /= samples;
  return out;
}

TEST_F(SqpSolverTest, SupportPolygonPullsTheComInsideWhileProbingForceTrackingDegrades) {
  {
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(StandingStateWithComOffset(0.07), InputVector::Zero(), false, &kin);
    ASSERT_GT(CalcSupportPolygonDistance(kin, 0), 0.05);
  }
  const ProbingOutcome off = RunProbing(&problem_, mpc_, false);
  const ProbingOutcome on = RunProbing(&problem_, mpc_, true);
  // Without the constraint the CoM moves towards the probing foot, out of the polygon, and the
  // force is tracked; with it the CoM stays inside and the force falls short.
  EXPECT_LT(off.mean_com_distance, -0.03);
  EXPECT_LT(off.mean_tracking_error, 2.0);
  EXPECT_GT(on.mean_com_distance, 0.0);
  EXPECT_GT(on.mean_tracking_error, off.mean_tracking_error + 5.0);
}

TEST_F(SqpSolverTest, WarmStartFromTheShiftedSolutionBeatsAColdStart) {
  const StateVector x0 = CentredStandingState();
  problem_.plan = CrawlForward(x0);
  SqpSettings one;
  one.iterations = 1;
  // Warm: ten real-time iterations at t = 0, then one at t = 0.01 from the shifted solution.
  SqpSolver warm(problem_, mpc_, one);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(IsUsable(warm.Solve(0.0, x0)));
  const StateVector x1 = warm.policy().CalcState(0.01);
  ASSERT_TRUE(IsUsable(warm.Solve(0.01, x1)));
  SqpSolver cold(problem_, mpc_, one);
  ASSERT_TRUE(IsUsable(cold.Solve(0.01, x1)));
  EXPECT_LT(warm.info().cost, cold.info().cost);
  EXPECT_LT(warm.info().constraint_violation, 0.1 * cold.info().constraint_violation);
}

TEST_F(SqpSolverTest, ANonFiniteStateIsReportedAndKeepsThePreviousPolicy) {
  const StateVector x0 = CentredStandingState();
  problem_.plan = MakeStandingPlan(AliengoCentroidal(), x0, 0.0);
  SqpSolver solver(problem_, mpc_, SqpSettings{});
  ASSERT_TRUE(IsUsable(solver.Solve(0.0, x0)));
  const double start = solver.policy().start_time();
  StateVector bad = x0;
  bad(idx::kBaseEuler) = std::nan("");
  EXPECT_EQ(solver.Solve(0.01, bad), SqpStatus::kNaN);
  EXPECT_FALSE(IsUsable(solver.info().status));
  EXPECT_EQ(solver.policy().start_time(), start);
}

// A call with its own iteration count (the probing walk's first call after a plan change,
// mpc.sqp_iterations_on_replan) takes that many and gets closer to the optimum than the one
// real-time iteration the settings give, from the same warm start.
TEST_F(SqpSolverTest, ACallMayTakeMoreIterationsThanTheSettings) {
  const StateVector x0 = CentredStandingState();
  problem_.plan = CrawlForward(x0);
  SqpSettings one;
  one.iterations = 1;
  SqpSolver a(problem_, mpc_, one);
  SqpSolver b(problem_, mpc_, one);
  ASSERT_TRUE(IsUsable(a.Solve(0.0, x0)));
  ASSERT_TRUE(IsUsable(b.Solve(0.0, x0)));
  ASSERT_TRUE(IsUsable(a.Solve(0.0, x0)));
  ASSERT_TRUE(IsUsable(b.Solve(0.0, x0, 3)));
  EXPECT_EQ(a.info().iterations, 1);
  EXPECT_EQ(b.info().iterations, 3);
  EXPECT_LT(b.info().constraint_violation + b.info().cost,
            a.info().constraint_violation + a.info().cost);
  // Zero or fewer count as one.
  ASSERT_TRUE(IsUsable(a.Solve(0.0, x0, 0)));
  EXPECT_EQ(a.info().iterations, 1);
}

TEST_F(SqpSolverTest, RejectsZeroIterations) {
  SqpSettings s;
  s.iterations = 0;
  try {
    SqpSolver solver(problem_, mpc_, s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("iterations = 0"), std::string::npos) << e.what();
  }
}

TEST(PolicyTest, InterpolatesLinearlyAndClampsOutsideTheHorizon) {
  Policy p(3);
  p.times() = {1.0, 1.5, 2.0};
  for (int i = 0; i < 3; ++i) {
    p.states()[static_cast<std::size_t>(i)].setConstant(i);
    p.inputs()[static_cast<std::size_t>(i)].setConstant(10.0 * i);
  }
  EXPECT_NEAR(p.CalcState(1.25)(0), 0.5, 1e-12);
  EXPECT_NEAR(p.CalcInput(1.75)(5), 15.0, 1e-12);
  EXPECT_NEAR(p.CalcState(0.0)(3), 0.0, 0.0);
  EXPECT_NEAR(p.CalcState(5.0)(3), 2.0, 0.0);
}

}  // namespace
}  // namespace surefoot::mpc
