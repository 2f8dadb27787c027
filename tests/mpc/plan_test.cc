// Mode schedule, swing splines, reference sampling, term activity and the problem factory's
// validation.

#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

using testing::AliengoCentroidal;

TEST(QuinticSplineTest, MeetsItsEndConditions) {
  const QuinticSpline s(0.4, 1.0, -0.5, 2.0, 3.0, 0.7, -1.0);
  EXPECT_NEAR(s.Position(0.0), 1.0, 1e-12);
  EXPECT_NEAR(s.Velocity(0.0), -0.5, 1e-12);
  EXPECT_NEAR(s.Acceleration(0.0), 2.0, 1e-12);
  EXPECT_NEAR(s.Position(0.4), 3.0, 1e-10);
  EXPECT_NEAR(s.Velocity(0.4), 0.7, 1e-9);
  EXPECT_NEAR(s.Acceleration(0.4), -1.0, 1e-8);
}

TEST(SwingReferenceTest, LiftsOffAndTouchesDownWithTheGivenVelocitiesOverTheApex) {
  const SwingShape shape{0.08, 0.2, -0.3};
  const Vector3 a(0.0, 0.0, 0.0), b(0.1, 0.02, 0.04);
  Vector3 p, v;
  CalcSwingReference(a, b, 1.0, 1.5, shape, 1.0, &p, &v);
  EXPECT_LT((p - a).norm(), 1e-12);
  EXPECT_NEAR(v.z(), 0.2, 1e-12);
  EXPECT_NEAR(v.head<2>().norm(), 0.0, 1e-12);
  CalcSwingReference(a, b, 1.0, 1.5, shape, 1.25, &p, &v);
  EXPECT_NEAR(p.z(), 0.02 + 0.08, 1e-12);
  EXPECT_NEAR(v.z(), 0.0, 1e-12);
  CalcSwingReference(a, b, 1.0, 1.5, shape, 1.5, &p, &v);
  EXPECT_LT((p - b).norm(), 1e-10);
  EXPECT_NEAR(v.z(), -0.3, 1e-9);
}

TEST(ModeScheduleTest, CrawlSwingsOneLegAtATimeInTheLateralSequence) {
  const ModeSchedule s = MakeCrawlSchedule(10.0, 4.0, 0.5, 0, 4);
  ASSERT_EQ(s.num_swings(), 4);
  const std::array<int, 4> expected{0, 3, 1, 2};  // FR, RL, FL, RR
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(s.swing(j).leg, expected[static_cast<std::size_t>(j)]);
    EXPECT_NEAR(s.swing(j).t_liftoff, 10.0 + j + 0.5, 1e-12);
    EXPECT_NEAR(s.swing(j).t_touchdown, 10.0 + j + 1.0, 1e-12);
  }
  for (double t = 9.0; t < 15.0; t += 0.01) {
    const ContactFlags c = s.ContactsAt(t);
    EXPECT_GE(c[0] + c[1] + c[2] + c[3], 3) << t;
  }
  EXPECT_FALSE(s.ContactsAt(10.7)[0]);
  EXPECT_TRUE(s.ContactsAt(10.2)[0]);
}

TEST(ModeScheduleTest, RejectsOverlappingSwingsOfOneLeg) {
  ModeSchedule s;
  s.AddSwing({2, 1.0, 2.0});
  try {
    s.AddSwing({2, 1.5, 2.5});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps"), std::string::npos) << e.what();
  }
}

TEST(ModeScheduleTest, RejectsASwingFractionOutsideTheUnitInterval) {
  try {
    MakeCrawlSchedule(0.0, 4.0, 1.5, 0, 4);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

class PlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    x0_ = testing::NominalStandingState();
    CrawlRequest request;
    request.first_leg = 0;
    request.base_displacement_B = Vector3(gait_.target_distance_m, 0.0, 0.0);
    plan_ = MakeCrawlPlan(AliengoCentroidal(), x0_, 0.0, gait_, request);
  }
  config::GaitConfig gait_;
  StateVector x0_;
  Plan plan_;
};

TEST_F(PlanTest, ForcesShareTheWeightAmongStanceFeet) {
  const double mg = AliengoCentroidal().mass() * 9.81;
  for (double t : {0.2, 0.75}) {
    NodeParams p;
    plan_.Sample(AliengoCentroidal(), t, &p);
    Vector3 sum = Vector3::Zero();
    int stance = 0;
    for (int leg = 0; leg < 4; ++leg) {
      const Vector3 f = p.u_ref.segment<3>(idx::Force(leg));
      sum += f;
      if (p.contact[static_cast<std::size_t>(leg)]) {
        ++stance;
        EXPECT_NEAR(f.z(), mg / (t < 0.5 ? 4.0 : 3.0), 1e-9);
      } else {
        EXPECT_EQ(f.norm(), 0.0);
      }
    }
    EXPECT_EQ(stance, t < 0.5 ? 4 : 3);
    EXPECT_NEAR(sum.z(), mg, 1e-9);
  }
}

TEST_F(PlanTest, JointReferencesReproduceTheFootReferences) {
  for (double t : {0.1, 0.6, 0.75, 0.9, 2.3}) {
    NodeParams p;
    plan_.Sample(AliengoCentroidal(), t, &p);
    NodeKinematics kin;
    AliengoCentroidal().CalcKinematics(p.x_ref, p.u_ref, false, &kin);
    for (std::size_t l = 0; l < 4; ++l) {
      EXPECT_LT((kin.p_WF[l] - p.p_WF_ref[l]).norm(), 1e-6) << "t " << t << " leg " << l;
      // The joint velocity reference moves the foot at its velocity reference (base moving too).
      const Vector3 v_base = (plan_.base_end - plan_.base_begin).head<3>() /
                             (plan_.t_base_end - plan_.t_base_begin);
      const Vector3 v = v_base + kin.RJ[l] * p.u_ref.segment<3>(idx::LegJointVelocities(static_cast<int>(l)));
      EXPECT_LT((v - p.v_WF_ref[l]).norm(), 1e-6) << "t " << t << " leg " << l;
    }
  }
}

TEST_F(PlanTest, BaseMovesLinearlyToTheTarget) {
  NodeParams p;
  plan_.Sample(AliengoCentroidal(), 2.0, &p);
  EXPECT_NEAR(p.x_ref(idx::kBasePosition) - x0_(idx::kBasePosition), 0.5 * gait_.target_distance_m, 1e-12);
  plan_.Sample(AliengoCentroidal(), 9.0, &p);
  EXPECT_NEAR(p.x_ref(idx::kBasePosition) - x0_(idx::kBasePosition), gait_.target_distance_m, 1e-12);
}

TEST_F(PlanTest, TouchdownsLandUnderTheTargetStance) {
  NodeParams p;
  plan_.Sample(AliengoCentroidal(), 4.5, &p);
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_NEAR(p.p_WF_ref[l].x() - plan_.p_WF_initial[l].x(), gait_.target_distance_m, 1e-9);
    EXPECT_NEAR(p.p_WF_ref[l].z(), plan_.p_WF_initial[l].z(), 1e-12);
  }
}

TEST_F(PlanTest, FootholdsAreTheInitialFeetUntilTheirTouchDownThenTheTarget) {
  for (int sw = 0; sw < plan_.schedule.num_swings(); ++sw) {
    const SwingPhase& s = plan_.schedule.swing(sw);
    const auto l = static_cast<std::size_t>(s.leg);
    EXPECT_EQ(plan_.FindSwingStart(sw), plan_.p_WF_initial[l]) << sw;
    EXPECT_EQ(plan_.FindFoothold(s.leg, s.t_liftoff - 0.1), plan_.p_WF_initial[l]) << sw;
    const Vector3 target = plan_.touchdowns[static_cast<std::size_t>(sw)].p_WF;
    EXPECT_EQ(plan_.FindFoothold(s.leg, s.t_touchdown + 0.1), target) << sw;
    ASSERT_GT((target - plan_.p_WF_initial[l]).norm(), 0.05) << sw;  // the cases differ
    // The swing reference leaves from the swing's start.
    NodeParams p;
    plan_.Sample(AliengoCentroidal(), s.t_liftoff + 1e-9, &p);
    EXPECT_LT((p.p_WF_ref[l] - plan_.FindSwingStart(sw)).norm(), 1e-6) << sw;
  }
}

TEST_F(PlanTest, ProbingWindowsSwitchTheProbingConstraints) {
  plan_.probing.leg = 0;
  plan_.probing.support_polygon_begin = 0.5;
  plan_.probing.support_polygon_end = 2.0;
  plan_.probing.forces[0] = {1.2, 1.3, Vector3(0, 0, 100)};
  plan_.probing.num_forces = 1;
  NodeParams p;
  plan_.Sample(AliengoCentroidal(), 0.4, &p);
  EXPECT_EQ(p.support_polygon_excluded_leg, -1);
  plan_.Sample(AliengoCentroidal(), 0.6, &p);
  EXPECT_EQ(p.support_polygon_excluded_leg, 0);
  EXPECT_EQ(p.probing_force_leg, -1);
  plan_.Sample(AliengoCentroidal(), 1.25, &p);
  EXPECT_EQ(p.probing_force_leg, 0);
  EXPECT_NEAR(p.f_probe_W.z(), 100.0, 0.0);
}

TEST(ActivityTest, WindowsRestrictAnEnabledTerm) {
  Activity a;
  EXPECT_TRUE(a.IsActiveAt(5.0));
  a.AddWindow(1.0, 2.0);
  EXPECT_FALSE(a.IsActiveAt(0.5));
  EXPECT_TRUE(a.IsActiveAt(1.5));
  EXPECT_FALSE(a.IsActiveAt(2.0));
  a.SetEnabled(false);
  EXPECT_FALSE(a.IsActiveAt(1.5));
}

TEST(ProblemFactoryTest, RejectsAZeroForceWeightNamingTheField) {
  config::MpcConfig mpc = testing::TestMpcConfig();
  mpc.r_force = 0.0;
  try {
    MakeLocomotionProblem(AliengoCentroidal(), mpc);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MpcConfig.r_force = 0"), std::string::npos) << e.what();
  }
}

TEST(ProblemFactoryTest, RejectsANegativeBarrierDelta) {
  config::MpcConfig mpc = testing::TestMpcConfig();
  mpc.support_polygon.delta = -0.1;
  try {
    MakeLocomotionProblem(AliengoCentroidal(), mpc);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("support_polygon.delta = -0.1"), std::string::npos) << e.what();
  }
}

TEST(ProblemFactoryTest, NamesEveryTerm) {
  const OptimalControlProblem p = MakeLocomotionProblem(AliengoCentroidal(), testing::TestMpcConfig());
  for (std::string_view n : {term_names::kStateTracking, term_names::kInputTracking,
                             term_names::kFootPositionTracking, term_names::kFootVelocityTracking,
                             term_names::kFinalStateTracking}) {
    EXPECT_NE(p.FindCost(n), nullptr) << n;
  }
  for (std::string_view n : {term_names::kStanceFootVelocity, term_names::kSwingZeroForce,
                             term_names::kSwingNormalVelocity}) {
    EXPECT_NE(p.FindEquality(n), nullptr) << n;
  }
  for (std::string_view n : {term_names::kFrictionCone, term_names::kFootPlacement,
                             term_names::kJointPositionLimits, term_names::kJointVelocityLimits,
                             term_names::kContactForceLimits, term_names::kSupportPolygon,
                             term_names::kProbingForce}) {
    EXPECT_NE(p.FindInequality(n), nullptr) << n;
  }
  EXPECT_EQ(p.FindCost("no_such_term"), nullptr);
}

}  // namespace
}  // namespace surefoot::mpc
