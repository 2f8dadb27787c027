// The stepping-probing state machine (probing/probing_machine.h) on a kinematic rig
// (probing_rig.h): every transition of the paper's Fig. 4, with scripted terrain.

#include "probing/probing_machine.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "probing_rig.h"

namespace surefoot::probing {
namespace {

using testing::kNoGround;
using testing::ProbingRig;

constexpr int kRL = 3;  // the first leg of a stride (the crawl's hind-first order)
// A moving foot meets the ground a little before the point its swing aims for (2 cm below the
// foothold): positions that come from a contact are this close to the target, m.
constexpr double kContactTolerance = 0.003;

// Every phase change of `leg` seen while stepping, in order.
class PhaseLog {
 public:
  void Collect(const ProbingMachine& m) {
    for (int i = 0; i < m.num_events(); ++i) {
      const Event& e = m.event(i);
      if (e.kind == EventKind::kPhaseChanged) phases_[static_cast<std::size_t>(e.leg)].push_back(e.to);
      events_.push_back(e);
    }
    for (int i = 0; i < m.num_reports(); ++i) reports_.push_back(m.report(i));
  }
  const std::vector<LegPhase>& phases(int leg) const { return phases_[static_cast<std::size_t>(leg)]; }
  const std::vector<ProbeReport>& reports() const { return reports_; }
  int Count(EventKind kind) const {
    return static_cast<int>(std::count_if(events_.begin(), events_.end(),
                                          [kind](const Event& e) { return e.kind == kind; }));
  }
  bool Saw(int leg, LegPhase phase) const {
    const auto& p = phases(leg);
    return std::find(p.begin(), p.end(), phase) != p.end();
  }

 private:
  std::array<std::vector<LegPhase>, kNumLegs> phases_;
  std::vector<Event> events_;
  std::vector<ProbeReport> reports_;
};

class ProbingMachineTest : public ::testing::Test {
 protected:
  // Steps the rig (logging) until `done` or the timeout; returns whether `done` held.
  template <typename Predicate>
  bool Run(Predicate done, double timeout_s) {
    return rig_.RunUntil(
        [&] {
          log_.Collect(rig_.machine());
          return done();
        },
        timeout_s);
  }
  bool RunTurn(int leg, double timeout_s = 30.0) {
    bool left = false;
    return Run(
        [&] {
          left = left || rig_.machine().phase(leg) != LegPhase::kStance;
          return left && rig_.machine().phase(leg) == LegPhase::kStance;
        },
        timeout_s);
  }

  ProbingRig rig_;
  PhaseLog log_;
};

TEST_F(ProbingMachineTest, RigidGroundTurnGoesThroughEveryProbingPhaseAndStepsAhead) {
  const Vector3 before = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  const std::vector<LegPhase> expected{LegPhase::kPreOpt, LegPhase::kSend, LegPhase::kOpt,
                                       LegPhase::kMove, LegPhase::kDetectContact, LegPhase::kProbe,
                                       LegPhase::kProbeAround, LegPhase::kStance};
  EXPECT_EQ(log_.phases(kRL), expected);
  // The foothold and four points around it, every one safe, each with all six forces.
  ASSERT_EQ(log_.reports().size(), 5u);
  for (const ProbeReport& r : log_.reports()) {
    EXPECT_EQ(r.verdict, ProbeVerdict::kSafe);
    EXPECT_EQ(r.forces_applied, kNumEnvelopeForces);
    EXPECT_EQ(r.leg, kRL);
    EXPECT_LT(r.displacement_m, 1e-9);
  }
  // The probe-around points: front, back, left, right, 2.5 cm from the foothold.
  const Vector3 centre = log_.reports()[0].p_WF;
  const std::array<Vector3, 4> offsets{Vector3(0.025, 0, 0), Vector3(-0.025, 0, 0),
                                       Vector3(0, 0.025, 0), Vector3(0, -0.025, 0)};
  for (int k = 0; k < 4; ++k) {
    const Vector3 d = log_.reports()[static_cast<std::size_t>(k + 1)].p_target_WF - centre;
    EXPECT_NEAR((d - offsets[static_cast<std::size_t>(k)]).head<2>().norm(), 0.0, 1e-9) << "point " << k + 1;
  }
  // The foot ends on the foothold, target distance ahead, and it is the latest safe one.
  const Vector3 after = rig_.feet()[kRL];
  // (The foot meets the ground a little before the point its swing aims for, 2 cm below it.)
  EXPECT_NEAR(after.x() - before.x(), 0.10, kContactTolerance);
  EXPECT_NEAR(after.y() - before.y(), 0.0, kContactTolerance);
  EXPECT_NEAR((rig_.machine().safe_footholds()[kRL] - after).norm(), 0.0, 1e-9);
  EXPECT_EQ(log_.Count(EventKind::kCollapseDetected), 0);
}

TEST_F(ProbingMachineTest, LegsTakeTurnsInCrawlOrderAndAStrideIsCounted) {
  rig_.Start();
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  for (int leg : order) ASSERT_TRUE(RunTurn(leg)) << "leg " << leg;
  EXPECT_EQ(rig_.machine().status().strides, 1u);
  EXPECT_EQ(log_.reports().size(), 20u);
  // Each foot stepped one target distance forward.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(rig_.feet()[static_cast<std::size_t>(leg)].x() - (0.5 + testing::RigGeometry().p_BF_nominal[static_cast<std::size_t>(leg)].x()), 0.10, kContactTolerance);
  }
}

TEST_F(ProbingMachineTest, PressesTheEnvelopeInIncreasingNormalForceEachForItsHold) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  const MotionPlan& m = rig_.machine().motion();
  ASSERT_EQ(m.num_forces, kNumEnvelopeForces);
  EXPECT_EQ(m.support_leg, kRL);
  EXPECT_TRUE(m.probing_leg_untrusted);
  for (int i = 0; i < kNumEnvelopeForces; ++i) {
    const mpc::ProbingForceSegment& seg = m.forces[static_cast<std::size_t>(i)];
    EXPECT_NEAR(seg.t_end - seg.t_begin, 0.1, 1e-12);
    if (i > 0) {
      EXPECT_NEAR(seg.t_begin, m.forces[static_cast<std::size_t>(i - 1)].t_end, 1e-12);
      EXPECT_GE(seg.f_W.z(), m.forces[static_cast<std::size_t>(i - 1)].f_W.z());
    }
  }
  EXPECT_DOUBLE_EQ(m.forces[5].f_W.z(), 120.0);
  EXPECT_DOUBLE_EQ(m.forces[0].f_W.z(), 40.0);
}

TEST_F(ProbingMachineTest, SupportPolygonHoldsFromBeforeLiftOffUntilTheLegIsDone) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kDetectContact; }, 10.0));
  const MotionPlan& m = rig_.machine().motion();
  EXPECT_EQ(m.support_leg, kRL);
  EXPECT_LE(m.sp_begin, rig_.t());
  EXPECT_GT(m.sp_end, rig_.t() + 100.0);
  // The base was moved so that the CoM is at least the required margin inside the triangle.
  ASSERT_TRUE(RunTurn(kRL));
  EXPECT_EQ(rig_.machine().motion().support_leg, -1);
}

TEST_F(ProbingMachineTest, EarlyContactStartsTheProbeWhereItHappened) {
  rig_.ground = [](double x, double) { return x > 0.15 && x < 0.40 ? 0.04 : 0.0; };  // a step up
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  ASSERT_FALSE(log_.reports().empty());
  const ProbeReport& r = log_.reports()[0];
  EXPECT_EQ(r.verdict, ProbeVerdict::kSafe);
  EXPECT_NEAR(r.p_WF.z(), 0.04 + testing::kFootRadius, 1e-6);  // on the step, above the target
  EXPECT_NEAR(r.p_target_WF.z(), testing::kFootRadius, 1e-9);
}

TEST_F(ProbingMachineTest, LateContactKeepsDescendingUntilTheGround) {
  rig_.ground = [](double x, double) { return x > 0.15 && x < 0.40 ? -0.04 : 0.0; };  // 4 cm lower
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  ASSERT_FALSE(log_.reports().empty());
  const ProbeReport& r = log_.reports()[0];
  EXPECT_EQ(r.verdict, ProbeVerdict::kSafe);
  EXPECT_NEAR(r.p_WF.z(), -0.04 + testing::kFootRadius, 1e-9);  // on the lower ground
  EXPECT_FALSE(log_.Saw(kRL, LegPhase::kLegUp));
}

TEST_F(ProbingMachineTest, OverExtensionWithoutContactHoldsTheLegUpAndTriesTheNextAlternative) {
  // A hole where the first foothold is; solid ground 7.5 cm further on.
  rig_.ground = [](double x, double) { return x > 0.30 && x < 0.40 ? kNoGround : 0.0; };
  rig_.Start();
  ASSERT_TRUE(Run([&] { return !log_.reports().empty(); }, 10.0));
  const ProbeReport first = log_.reports()[0];
  EXPECT_EQ(first.verdict, ProbeVerdict::kNoContact);
  EXPECT_EQ(first.attempt, 0);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kLegUp; }, 2.0));
  // The next request asks for the first alternative, 7.5 cm ahead of the probing point.
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kOpt; }, 5.0));
  const StrideRequest& request = rig_.machine().request();
  EXPECT_NEAR(request.p_ref_WF[kRL].x() - first.p_target_WF.x(), 0.075, 1e-9);
  EXPECT_NEAR(request.p_ref_WF[kRL].y() - first.p_target_WF.y(), 0.0, 1e-9);
  ASSERT_TRUE(RunTurn(kRL));
  EXPECT_EQ(log_.reports()[1].attempt, 1);
  EXPECT_EQ(log_.reports()[1].verdict, ProbeVerdict::kSafe);
  EXPECT_EQ(rig_.machine().alternatives_used(), 1u);
  EXPECT_NEAR(rig_.machine().safe_footholds()[kRL].x(), first.p_target_WF.x() + 0.075, kContactTolerance);
}

TEST_F(ProbingMachineTest, CollapseLiftsTheFootBelowTheHipAndProbesAnAlternative) {
  const double x_collapse = 0.5 - 0.24 + 0.10;  // RL's first foothold
  rig_.collapsible = [x_collapse](double x, double) { return std::abs(x - x_collapse) < 0.03; };
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kLegUp; }, 10.0));
  ASSERT_EQ(log_.reports().size(), 1u);
  EXPECT_EQ(log_.reports()[0].verdict, ProbeVerdict::kCollapsed);
  EXPECT_GT(log_.reports()[0].displacement_m, 0.03);
  EXPECT_LT(log_.reports()[0].forces_applied, kNumEnvelopeForces);
  EXPECT_EQ(log_.Count(EventKind::kCollapseDetected), 1);
  EXPECT_EQ(rig_.machine().status().collapses, 1u);
  // Held at the fixed point below the hip: the nominal foot raised by leg_up_lift_m.
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) != LegPhase::kLegUp; }, 2.0));
  const Vector3 up = rig_.feet()[kRL];
  EXPECT_NEAR(up.z() - (testing::kBaseHeight - 0.40), 0.12, 1e-3);
  ASSERT_TRUE(RunTurn(kRL));
  EXPECT_EQ(log_.reports()[1].attempt, 1);
  EXPECT_EQ(log_.reports()[1].verdict, ProbeVerdict::kSafe);
}

TEST_F(ProbingMachineTest, CollapseDuringProbeAroundCountsAndMovesToTheNextAlternative) {
  // Only the point 2.5 cm in front of the first foothold gives way.
  const double x_front = 0.5 - 0.24 + 0.10 + 0.025;
  rig_.collapsible = [x_front](double x, double) { return std::abs(x - x_front) < 0.005; };
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL, 60.0));
  ASSERT_GE(log_.reports().size(), 3u);
  EXPECT_EQ(log_.reports()[0].verdict, ProbeVerdict::kSafe);  // the foothold itself held
  EXPECT_EQ(log_.reports()[1].point, 1);                      // front
  EXPECT_EQ(log_.reports()[1].verdict, ProbeVerdict::kCollapsed);
  EXPECT_EQ(rig_.machine().probe_around_failures(), 1u);
  EXPECT_EQ(log_.reports()[2].attempt, 1);  // the next alternative, probed from the start
  EXPECT_EQ(log_.reports()[2].point, 0);
  EXPECT_NEAR(rig_.machine().safe_footholds()[kRL].x(), x_front - 0.025 + 0.075, kContactTolerance);
}

TEST_F(ProbingMachineTest, EveryAlternativeCollapsingReturnsToTheSafeFootholdAndStops) {
  rig_.collapsible = [](double x, double) { return x > 0.30 && x < 0.70; };  // all four footholds
  const Vector3 safe = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 60.0));
  EXPECT_EQ(log_.reports().size(), 4u);  // the TO's foothold and three alternatives
  for (const ProbeReport& r : log_.reports()) EXPECT_EQ(r.verdict, ProbeVerdict::kCollapsed);
  EXPECT_TRUE(log_.Saw(kRL, LegPhase::kReturnSafe));
  EXPECT_EQ(log_.Count(EventKind::kReturnSafe), 1);
  EXPECT_EQ(rig_.machine().return_safe_count(), 1u);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kAlternativesExhausted);
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);  // back where it stood
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(rig_.machine().phase(leg), LegPhase::kStance);
  EXPECT_EQ(rig_.machine().motion().support_leg, -1);
  EXPECT_EQ(rig_.machine().motion().air_leg, -1);
}

TEST_F(ProbingMachineTest, OperatorStopWhileProbingReturnsTheFootFirst) {
  const Vector3 safe = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  rig_.machine().RequestStop(false);
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 10.0));
  EXPECT_TRUE(log_.Saw(kRL, LegPhase::kReturnSafe));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kOperatorStop);
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);
}

TEST_F(ProbingMachineTest, OperatorStopBeforeTheFootMovesStopsAtOnce) {
  rig_.planner_delay_s = 1.0;
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kOpt; }, 1.0));
  rig_.machine().RequestStop(false);
  rig_.Step();
  log_.Collect(rig_.machine());
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kStance);
  EXPECT_FALSE(log_.Saw(kRL, LegPhase::kReturnSafe));
  EXPECT_EQ(log_.Count(EventKind::kWalkStopped), 1);
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 2.0));
}

TEST_F(ProbingMachineTest, OperatorReturnSafeDuringLegUpReturnsTheFoot) {
  const double x_collapse = 0.5 - 0.24 + 0.10;
  rig_.collapsible = [x_collapse](double x, double) { return std::abs(x - x_collapse) < 0.03; };
  const Vector3 safe = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kLegUp; }, 10.0));
  rig_.machine().RequestStop(true);
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 10.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kOperatorReturnSafe);
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);
}

TEST_F(ProbingMachineTest, PlannerFailureStopsTheWalkWithoutMovingAFoot) {
  rig_.planner_fails = true;
  const auto feet = rig_.feet();
  rig_.Start();
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 5.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kPlanningFailed);
  EXPECT_EQ(log_.Count(EventKind::kPlanningFailed), 1);
  EXPECT_FALSE(log_.Saw(kRL, LegPhase::kMove));
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(rig_.feet()[static_cast<std::size_t>(leg)], feet[static_cast<std::size_t>(leg)]);
}

TEST_F(ProbingMachineTest, PlannerSilenceTimesOut) {
  rig_.planner_silent = true;
  rig_.Start();
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 10.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kPlanningFailed);
  EXPECT_GE(rig_.t(), 5.0);  // planning_timeout_s
}

TEST_F(ProbingMachineTest, ResponsesToEarlierRequestsAreIgnored) {
  rig_.planner_delay_s = 0.3;
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kOpt; }, 1.0));
  StrideResponse stale;
  stale.id = rig_.machine().request().id + 7;
  stale.status = mpc::ToStatus::kSolved;
  rig_.machine().Step(rig_.Input(), &stale);
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kOpt);
}

TEST_F(ProbingMachineTest, StanceFootGivingWayWhileAnotherLegProbesReturnsBothAndStops) {
  const Vector3 safe = rig_.feet()[kRL];
  const Vector3 fr = rig_.feet()[0];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));  // FR's foothold drops
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 20.0));
  EXPECT_EQ(log_.Count(EventKind::kStanceCollapse), 1);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  // The probing foot first, then FR, each back where it last stood safely.
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);
  EXPECT_TRUE(log_.Saw(0, LegPhase::kReturnSafe));
  EXPECT_LT((rig_.feet()[0] - fr).norm(), kContactTolerance);
  EXPECT_EQ(rig_.machine().return_safe_count(), 2u);
}

TEST_F(ProbingMachineTest, StanceCollapseSendsTheFootBackToItsPreviousSafeFoothold) {
  const Vector3 rl_before = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));  // RL has stepped onto a new (probed) foothold
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));  // it gives way under the load that came later
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 20.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  EXPECT_LT((rig_.feet()[kRL] - rl_before).norm(), kContactTolerance);
  EXPECT_LT((rig_.machine().safe_footholds()[kRL] - rl_before).norm(), 1e-9);
}

TEST_F(ProbingMachineTest, AlternativesLieAheadInTheWalkDirection) {
  rig_.ground = [](double, double y) { return y < -0.17 && y > -0.30 ? kNoGround : 0.0; };
  rig_.collapsible = [](double, double) { return false; };
  // Walking to the right: the hole lies under the right legs' first targets (10 cm to the right
  // of their nominal stance); RL and FL step first, then RR finds no ground and tries the first
  // alternative, 7.5 cm further right.
  rig_.Start(Vector2(0.0, -1.0));
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(RunTurn(order[0]));
  ASSERT_TRUE(RunTurn(order[1]));
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[2]) == LegPhase::kLegUp; }, 20.0));
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[2]) == LegPhase::kOpt; }, 5.0));
  const ProbeReport& failed = log_.reports().back();
  const StrideRequest& request = rig_.machine().request();
  const Vector3 d = request.p_ref_WF[static_cast<std::size_t>(order[2])] - failed.p_target_WF;
  EXPECT_NEAR(d.x(), 0.0, 1e-9);
  EXPECT_NEAR(d.y(), -0.075, 1e-9);
}

TEST_F(ProbingMachineTest, AbortEndsTheWalkAtOnce) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kDetectContact; }, 10.0));
  rig_.machine().Abort(rig_.t());
  EXPECT_FALSE(rig_.machine().walking());
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kAborted);
  EXPECT_EQ(rig_.machine().motion().air_leg, -1);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(rig_.machine().phase(leg), LegPhase::kStance);
}

TEST(ProbingSettingsTest, RefusesOutOfRangeFiguresNamingTheField) {
  config::ControllerConfig c;
  c.probing.swing_duration_s = 0.0;
  try {
    MakeProbingSettings(c);
    FAIL() << "accepted a zero swing duration";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("probing.swing_duration_s = 0"), std::string::npos) << e.what();
  }
  c = config::ControllerConfig{};
  c.probing.alternative_footholds = 11;
  EXPECT_THROW(MakeProbingSettings(c), std::invalid_argument);
}

}  // namespace
}  // namespace surefoot::probing
