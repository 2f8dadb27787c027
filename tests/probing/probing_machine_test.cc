// The stepping-probing state machine (probing/probing_machine.h) on a kinematic rig
// (probing_rig.h): every transition of the paper's Fig. 4, with scripted terrain.

#include "probing/probing_machine.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "model/support_polygon.h"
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
  ProbingMachineTest() = default;
  explicit ProbingMachineTest(const ProbingSettings& settings) : rig_(settings) {}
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

// What a probe reports it applied, and so what the foothold is trusted with, is each hold's force
// over the hold, not the sample at its end: there the force is already the next hold's, or after
// the last (the heaviest) the released foot's.
TEST_F(ProbingMachineTest, EachHoldReportsTheForceHeldOverItNotTheSampleAtItsEnd) {
  rig_.press_follows_plan = true;
  rig_.Start();
  ASSERT_TRUE(Run([&] { return !log_.reports().empty(); }, 20.0));
  const ProbeReport& r = log_.reports().front();
  ASSERT_EQ(r.verdict, ProbeVerdict::kSafe);
  ASSERT_EQ(r.forces_applied, kNumEnvelopeForces);
  for (std::size_t i = 0; i < r.applied_W.size(); ++i) {
    EXPECT_NEAR((r.applied_W[i] - r.envelope_W[i]).norm(), 0.0, 1e-9) << "hold " << i;
  }
  EXPECT_DOUBLE_EQ(r.applied_W.back().z(), 120.0);
  // The foothold, once the leg is done, is trusted with the heaviest hold, not the release.
  ASSERT_TRUE(RunTurn(kRL));
  EXPECT_DOUBLE_EQ(rig_.machine().status().trusted_load_n[static_cast<std::size_t>(kRL)], 120.0);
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

// A foot stopped by the ground whose push never reaches the contact threshold (the swing's
// stiffness is all that pushes a blocked swing foot) is a contact once its descent has ended and
// dwelt: the probe starts there, and the presses test the foothold.
TEST_F(ProbingMachineTest, AFootStoppedByTheGroundBelowTheContactThresholdIsAContact) {
  rig_.unflagged = [](double x, double) { return x > 0.30 && x < 0.40; };
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL, 60.0));
  ASSERT_EQ(log_.reports().size(), 5u);  // the foothold and the four points around it
  for (const ProbeReport& r : log_.reports()) {
    EXPECT_EQ(r.verdict, ProbeVerdict::kSafe);
    EXPECT_EQ(r.attempt, 0);
    EXPECT_NEAR(r.p_WF.z(), testing::kFootRadius, 1e-9);  // on the ground, where it stopped
  }
  EXPECT_FALSE(log_.Saw(kRL, LegPhase::kLegUp));
  EXPECT_EQ(rig_.machine().alternatives_used(), 0u);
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

// With a retake after a stance collapse (stance_collapse_retakes 1; the shipped 0 stops).
class RetakeTest : public ProbingMachineTest {
 protected:
  RetakeTest() : ProbingMachineTest(OneRetake()) {}
  static ProbingSettings OneRetake() {
    ProbingSettings s = testing::RigSettings();
    s.probing.stance_collapse_retakes = 1;
    return s;
  }
};

TEST_F(ProbingMachineTest, StanceFootGivingWayWhileAnotherLegProbesReturnsBothAndStops) {
  const Vector3 safe = rig_.feet()[kRL];
  const Vector3 fr = rig_.feet()[0];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));  // FR's foothold drops
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 20.0));
  EXPECT_EQ(log_.Count(EventKind::kStanceCollapse), 1);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  // Each back where it last stood safely (FR first: APressingFootStaysDown... below).
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);
  EXPECT_TRUE(log_.Saw(0, LegPhase::kReturnSafe));
  EXPECT_LT((rig_.feet()[0] - fr).norm(), kContactTolerance);
  EXPECT_EQ(rig_.machine().return_safe_count(), 2u);
}

// A foot that was pressing when a stance foothold gave way is on ground that has held so far:
// it stays down as a support (the press released) while the sunken foot goes back, and only
// then returns to its own safe foothold. Lifting it first would leave the robot on the sinking
// foot and two others (the plank suite at 9bf47c5, seed 5, fell so).
TEST_F(ProbingMachineTest, APressingFootStaysDownWhileTheSunkenStanceFootGoesBackFirst) {
  const Vector3 safe = rig_.feet()[kRL];
  const Vector3 fr = rig_.feet()[0];
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  const Vector3 pressed = rig_.feet()[kRL];
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));  // FR's foothold drops
  ASSERT_TRUE(Run([&] { return log_.Count(EventKind::kStanceCollapse) == 1; }, 1.0));
  EXPECT_EQ(rig_.machine().motion().num_forces, 0);  // the press is released
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kStance);
  EXPECT_EQ(rig_.machine().phase(0), LegPhase::kReturnSafe);
  // Until FR stands again, RL does not move.
  bool fr_back = false;
  ASSERT_TRUE(Run(
      [&] {
        EXPECT_LT((rig_.feet()[kRL] - pressed).norm(), 1e-9) << "t " << rig_.t();
        fr_back = rig_.machine().phase(0) == LegPhase::kStance;
        return fr_back;
      },
      20.0));
  EXPECT_LT((rig_.feet()[0] - fr).norm(), kContactTolerance);
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kReturnSafe);  // now RL goes back
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 20.0));
  EXPECT_LT((rig_.feet()[kRL] - safe).norm(), kContactTolerance);
  EXPECT_LT((rig_.feet()[0] - fr).norm(), kContactTolerance);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  EXPECT_EQ(rig_.machine().return_safe_count(), 2u);
}

// When a probed foothold gives way the base lurches and its position estimate jumps: every
// estimated stance foot moves alike. That is no stance collapse (a collapse is a foot moving
// against the others).
TEST_F(ProbingMachineTest, StanceFeetMovingAlikeAreNoStanceCollapse) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  for (int leg = 0; leg < 4; ++leg) {
    if (leg != kRL) rig_.DisplaceFoot(leg, Vector3(0.04, -0.02, -0.04));
  }
  ASSERT_TRUE(RunTurn(kRL));
  EXPECT_EQ(log_.Count(EventKind::kStanceCollapse), 0);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kNone);
  EXPECT_TRUE(rig_.machine().walking());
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

// The same where the previous safe foothold stops the foot without raising its contact flag: the
// foot is down there all the same, and the walk stops as after any stance collapse.
TEST_F(ProbingMachineTest, StanceCollapseRecoveryOntoGroundThatRaisesNoFlagStillEnds) {
  const Vector3 rl_before = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  rig_.unflagged = [&](double x, double) { return std::abs(x - rl_before.x()) < 0.03; };
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 30.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  EXPECT_FALSE(rig_.machine().stranded());
  EXPECT_LT((rig_.feet()[kRL] - rl_before).norm(), kContactTolerance);
}

// And where that foothold has gone meanwhile: the foot finds no ground, it is held up below the
// hip on three legs, and the walk stops there, saying why; nothing more happens by itself.
TEST_F(ProbingMachineTest, NoGroundAtTheSafeFootholdHoldsTheFootUpAndStops) {
  const Vector3 rl_before = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  rig_.ground = [&](double x, double) {
    return std::abs(x - rl_before.x()) < 0.03 ? kNoGround : 0.0;
  };
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));
  ASSERT_TRUE(Run([&] { return rig_.machine().stranded(); }, 30.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kSafeFootholdGone);
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kLegUp);
  (void)Run([] { return false; }, 10.0);  // 10 s on
  EXPECT_TRUE(rig_.machine().stranded());
  EXPECT_EQ(rig_.machine().phase(kRL), LegPhase::kLegUp);
  EXPECT_GT(rig_.feet()[kRL].z(), testing::kFootRadius + 0.05);  // held up, clear of the ground
  for (int leg : order) {
    if (leg != kRL) EXPECT_EQ(rig_.machine().phase(leg), LegPhase::kStance) << "leg " << leg;
  }
  EXPECT_EQ(ToString(StopReason::kSafeFootholdGone),
            "no ground at the latest safe foothold: held up on three legs");
}

// With a retake: FR's foothold drops while RL probes; RL goes back, then FR goes
// back to its previous safe foothold, takes its turn again (probing anew), and the walk goes on
// with RL's interrupted turn, then the rest of the stride.
TEST_F(RetakeTest, StanceCollapseIsRetakenAndTheWalkGoesOn) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));  // FR's foothold drops
  // FR retakes its turn: it probes again ...
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(0) == LegPhase::kProbe; }, 30.0));
  EXPECT_EQ(rig_.machine().stance_retakes(), 1u);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kNone);
  ASSERT_TRUE(RunTurn(0));
  // ... then RL's interrupted turn, then the stride goes on in the crawl order.
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  for (int leg : order) ASSERT_TRUE(RunTurn(leg)) << "leg " << leg;
  EXPECT_TRUE(rig_.machine().walking());
  EXPECT_EQ(rig_.machine().status().strides, 1u);
  EXPECT_EQ(log_.Count(EventKind::kStanceCollapse), 1);
}

// A second collapse of the same leg in the same stride stops the walk (one retake per stride).
TEST_F(RetakeTest, ASecondStanceCollapseOfTheLegInTheStrideStopsTheWalk) {
  rig_.Start();
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 10.0));
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(0) == LegPhase::kProbe; }, 30.0));
  ASSERT_TRUE(RunTurn(0));
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(kRL) == LegPhase::kProbe; }, 30.0));
  rig_.DisplaceFoot(0, Vector3(0.0, 0.0, -0.05));  // FR again, within the same stride
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 30.0));
  EXPECT_EQ(rig_.machine().stance_retakes(), 1u);
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kStanceCollapse);
  EXPECT_EQ(log_.Count(EventKind::kStanceCollapse), 2);
}

// A retake does not probe the foothold that gave way again: RL's new foothold drops under a
// later leg's probe; RL goes back to its previous safe foothold, and its retake (the same stride
// target, so the same reference foothold) starts at the first alternative, 7.5 cm ahead of the
// foothold that gave way. Probed there again it would hold the probe once more and give way under
// the same later load (the plank suite at da4d61c with one retake, seed 3, stopped so).
TEST_F(RetakeTest, ARetakeStartsAtTheFirstAlternativeAheadOfTheFootholdThatGaveWay) {
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  const Vector3 gave_way = rig_.machine().safe_footholds()[kRL];
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));
  ASSERT_TRUE(Run([&] { return log_.Count(EventKind::kStanceCollapse) == 1; }, 1.0));
  const std::size_t reports_before = log_.reports().size();
  ASSERT_TRUE(Run([&] { return rig_.machine().stance_retakes() == 1; }, 40.0));
  ASSERT_TRUE(RunTurn(kRL, 40.0));
  ASSERT_GT(log_.reports().size(), reports_before);
  for (std::size_t i = reports_before; i < log_.reports().size(); ++i) {
    const ProbeReport& r = log_.reports()[i];
    if (r.leg != kRL) continue;
    EXPECT_EQ(r.attempt, 1) << "report " << i;
    EXPECT_GT((r.p_target_WF - gave_way).head<2>().norm(), 0.04) << "report " << i;
  }
  const Vector3 d = rig_.machine().safe_footholds()[kRL] - gave_way;
  EXPECT_NEAR(d.x(), 0.075, kContactTolerance);
  EXPECT_NEAR(d.y(), 0.0, kContactTolerance);
  EXPECT_GE(rig_.machine().alternatives_used(), 1u);
  EXPECT_TRUE(rig_.machine().walking());
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kNone);
}

// Where the foothold that gave way was itself an alternative (its turn's first foothold failed
// the probe), the retake starts at the next alternative: neither of the two is probed again.
TEST_F(RetakeTest, ARetakeSkipsEveryFootholdOfTheTurnThatFailed) {
  const double x_collapse = 0.5 - 0.24 + 0.10;  // RL's first foothold gives way under the probe
  rig_.collapsible = [x_collapse](double x, double) { return std::abs(x - x_collapse) < 0.03; };
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  ASSERT_EQ(log_.reports().back().attempt, 1);
  const Vector3 gave_way = rig_.machine().safe_footholds()[kRL];
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));
  ASSERT_TRUE(Run([&] { return rig_.machine().stance_retakes() == 1; }, 40.0));
  const std::size_t reports_before = log_.reports().size();
  ASSERT_TRUE(RunTurn(kRL, 40.0));
  ASSERT_GT(log_.reports().size(), reports_before);
  for (std::size_t i = reports_before; i < log_.reports().size(); ++i) {
    if (log_.reports()[i].leg == kRL) EXPECT_EQ(log_.reports()[i].attempt, 2) << "report " << i;
  }
  // One alternative in the first turn, one more in the retake (the skipped one is not counted
  // twice).
  EXPECT_EQ(rig_.machine().alternatives_used(), 2u);
  EXPECT_NEAR((rig_.machine().safe_footholds()[kRL] - gave_way).x(), 0.075, kContactTolerance);
  EXPECT_TRUE(rig_.machine().walking());
}

// With no alternative after the one that gave way, the retake has nothing to probe: the walk
// stops with the foot on its previous safe foothold, saying so.
class NoAlternativeRetakeTest : public ProbingMachineTest {
 protected:
  NoAlternativeRetakeTest() : ProbingMachineTest(Settings()) {}
  static ProbingSettings Settings() {
    ProbingSettings s = testing::RigSettings();
    s.probing.stance_collapse_retakes = 1;
    s.probing.alternative_footholds = 0;
    return s;
  }
};

TEST_F(NoAlternativeRetakeTest, ARetakeWithNoAlternativeLeftStopsTheWalk) {
  const Vector3 rl_before = rig_.feet()[kRL];
  rig_.Start();
  ASSERT_TRUE(RunTurn(kRL));
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  ASSERT_TRUE(Run([&] { return rig_.machine().phase(order[1]) == LegPhase::kProbe; }, 20.0));
  rig_.DisplaceFoot(kRL, Vector3(0.0, 0.0, -0.05));
  const std::size_t reports_before = log_.reports().size();
  ASSERT_TRUE(Run([&] { return !rig_.machine().walking(); }, 40.0));
  EXPECT_EQ(rig_.machine().status().stop_reason, StopReason::kAlternativesExhausted);
  EXPECT_LT((rig_.feet()[kRL] - rl_before).norm(), kContactTolerance);
  for (std::size_t i = reports_before; i < log_.reports().size(); ++i) {
    EXPECT_NE(log_.reports()[i].leg, kRL) << "report " << i;
  }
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

// A foothold is trusted with the load it was shown to hold: the rig's feet report 60 N at every
// hold, so once RL stands on its probed foothold, RR's move (two turns later: RR lifts, and the
// CoM leans towards the FR-RL diagonal) puts no more than 60 N of the robot's 211 N on it
// (quasi-statically, by the CoM's place in the triangle); with the limit off it leans onto RL
// harder.
double RlLoadAtTheNextMove(double trusted_load_factor) {
  ProbingSettings settings = testing::RigSettings();
  settings.probing.trusted_load_factor = trusted_load_factor;
  ProbingGeometry geometry = testing::RigGeometry();
  geometry.weight_n = 211.0;
  testing::ProbingRig rig(settings, geometry);
  rig.Start();
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  bool left = false;
  EXPECT_TRUE(rig.RunUntil(
      [&] {
        left = left || rig.machine().phase(kRL) != LegPhase::kStance;
        return left && rig.machine().phase(kRL) == LegPhase::kStance;
      },
      30.0));
  EXPECT_NEAR(rig.machine().trusted_loads()[kRL], 60.0, 1e-9);
  EXPECT_TRUE(std::isinf(rig.machine().trusted_loads()[0]));
  // The status (telemetry's ctl_trust_*, the state segment) says the same.
  EXPECT_NEAR(rig.machine().status().trusted_load_n[kRL], 60.0, 1e-9);
  EXPECT_TRUE(std::isinf(rig.machine().status().trusted_load_n[0]));
  const int next = order[2];
  EXPECT_EQ(next, 2);  // RR
  EXPECT_TRUE(rig.RunUntil([&] { return rig.machine().phase(next) == LegPhase::kMove; }, 10.0));
  const MotionPlan& m = rig.machine().motion();
  model::Triangle2 triangle;
  std::size_t k = 0, rl = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (leg == next) continue;
    if (leg == kRL) rl = k;
    triangle[k++] = rig.feet()[static_cast<std::size_t>(leg)].head<2>();
  }
  const Eigen::Vector2d com = m.base_end.head<2>();  // the rig's CoM is the base origin
  EXPECT_GE(model::CalcSupportMargin(triangle, com), settings.probing.support_margin_m - 1e-9);
  return geometry.weight_n * model::CalcLoadShares(triangle, com)[rl];
}

TEST(ProbingLoadTest, AStanceFootCarriesNoMoreThanItHeldWhenProbed) {
  const double limited = RlLoadAtTheNextMove(1.0);
  const double free = RlLoadAtTheNextMove(0.0);
  EXPECT_LE(limited, 60.0 + 1e-6);
  EXPECT_GT(free, 70.0);
}

// Limits the three feet cannot meet together (each foot shown to hold 60 N, 180 N for a 300 N
// robot): the move aims for the point that overloads them least, the one where the largest
// share is smallest, not for the unlimited lean.
TEST(ProbingLoadTest, LimitsNoPointMeetsGiveTheLeastOverload) {
  ProbingSettings settings = testing::RigSettings();
  ProbingGeometry geometry = testing::RigGeometry();
  geometry.weight_n = 300.0;
  testing::ProbingRig rig(settings, geometry);
  rig.Start();
  const std::array<int, 4> order = mpc::CrawlLegOrder(kRL);
  for (int turn = 0; turn < 4; ++turn) {
    const int leg = order[static_cast<std::size_t>(turn)];
    bool left = false;
    ASSERT_TRUE(rig.RunUntil(
        [&] {
          left = left || rig.machine().phase(leg) != LegPhase::kStance;
          return left && rig.machine().phase(leg) == LegPhase::kStance;
        },
        30.0));
  }
  for (double load : rig.machine().trusted_loads()) EXPECT_NEAR(load, 60.0, 1e-9);
  const std::uint64_t unmet = rig.machine().load_limits_unmet();
  ASSERT_TRUE(rig.RunUntil([&] { return rig.machine().phase(kRL) == LegPhase::kMove; }, 10.0));
  EXPECT_EQ(rig.machine().load_limits_unmet(), unmet + 1);
  model::Triangle2 triangle;
  std::size_t k = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (leg != kRL) triangle[k++] = rig.feet()[static_cast<std::size_t>(leg)].head<2>();
  }
  const Eigen::Vector2d com = rig.machine().motion().base_end.head<2>();
  const std::array<double, 3> shares = model::CalcLoadShares(triangle, com);
  const double largest = *std::max_element(shares.begin(), shares.end());
  // Near a third each (the centroid lies 8 cm inside, more than the 5 cm margin).
  EXPECT_LT(largest, 1.0 / 3.0 + 1e-3);
  EXPECT_GE(model::CalcSupportMargin(triangle, com), settings.probing.support_margin_m - 1e-9);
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
  c = config::ControllerConfig{};
  c.probing.stance_collapse_retakes = -1;
  try {
    MakeProbingSettings(c);
    FAIL() << "accepted -1 retakes";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "probing.stance_collapse_retakes = -1 is out of range (allowed: 0..10)");
  }
  c = config::ControllerConfig{};
  c.probing.blocked_contact_m = std::nan("");
  EXPECT_THROW(MakeProbingSettings(c), std::invalid_argument);
  c = config::ControllerConfig{};
  c.probing.trusted_load_factor = std::nan("");
  try {
    MakeProbingSettings(c);
    FAIL() << "accepted a NaN factor";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "probing.trusted_load_factor = nan is out of range (allowed: 0..10)");
  }
}

// A map-aided response (daemon::StridePlannerComponent's VFA): the probing leg's target with a
// safe region 4 cm behind its reference. Where the TO's touch-down lies in the region the machine
// probes it; where the relaxed barrier let it out (here: at the reference), the VFA's foothold.
// Either way the way there carries the region into the MPC's plan (the air segments).
mpc::FootholdRegion BoxAround(const Vector3& c, double half) {
  mpc::FootholdRegion r;
  r.A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0;
  r.b << half - c.x(), half + c.x(), half - c.y(), half + c.y();
  return r;
}

TEST_F(ProbingMachineTest, AResponsesSafeRegionKeepsTheProbingFootholdInsideIt) {
  for (const bool to_inside : {true, false}) {
    SCOPED_TRACE(to_inside ? "the TO touched down inside" : "the TO touched down outside");
    ProbingRig rig;
    Vector3 vfa = Vector3::Zero();
    Vector3 to = Vector3::Zero();
    rig.edit_response = [&](const StrideRequest& request, StrideResponse* r) {
      const auto l = static_cast<std::size_t>(request.leg);
      vfa = request.p_ref_WF[l] - Vector3(0.04, 0.0, 0.0);
      mpc::TouchdownTarget& t = r->targets[l];
      t.p_WF = vfa;
      t.has_region = true;
      t.region = BoxAround(vfa, 0.02);
      to = to_inside ? Vector3(vfa + Vector3(0.01, 0.0, 0.0)) : request.p_ref_WF[l];
      r->result.envelope.p_WF = to;
    };
    rig.Start();
    ASSERT_TRUE(rig.RunUntil([&] { return rig.machine().phase(kRL) == LegPhase::kDetectContact; },
                             10.0));
    const MotionPlan& m = rig.machine().motion();
    ASSERT_EQ(m.air_leg, kRL);
    ASSERT_GT(m.num_air, 0);
    const Vector3 expected = to_inside ? to : vfa;
    // The first segment aims press_depth_m below the foothold (level ground: straight down).
    EXPECT_NEAR((m.air[0].p_end - expected).head<2>().norm(), 0.0, 1e-9);
    for (int i = 0; i < m.num_air; ++i) {
      const AirSegment& seg = m.air[static_cast<std::size_t>(i)];
      EXPECT_TRUE(seg.has_region) << i;
      EXPECT_EQ(seg.region.b, BoxAround(vfa, 0.02).b) << i;
    }
    // Its first probe is there, and a later lift (probe-around) carries no region.
    ASSERT_TRUE(rig.RunUntil([&] { return rig.machine().num_reports() > 0; }, 20.0));
    EXPECT_NEAR((rig.machine().report(0).p_target_WF - expected).head<2>().norm(), 0.0, 1e-9);
    ASSERT_TRUE(rig.RunUntil([&] { return rig.machine().phase(kRL) == LegPhase::kProbeAround &&
                                          rig.machine().motion().air_leg == kRL; },
                             10.0));
    EXPECT_FALSE(rig.machine().motion().air[0].has_region);
  }
}

}  // namespace
}  // namespace surefoot::probing
