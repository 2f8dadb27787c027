// Three-leg stance in the simulator: each foot in turn is lifted and held 10 s with the CoM
// inside the support triangle of the other three, then put down; and the contact detector
// reports the put-down foot's touch-down within three samples of ODE's.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/integration/wbc_sim_rig.h"

namespace surefoot::wbc {
namespace {

using testing::WbcSimRig;

// Runs until the modes reach `phase` (or `timeout_s` passes); returns whether they did.
bool RunUntilPhase(WbcSimRig* rig, LiftPhase phase, double timeout_s) {
  const long limit = std::lround(timeout_s * 250.0);
  for (long i = 0; i < limit; ++i) {
    if (rig->controller().modes().phase() == phase) return true;
    rig->Cycle();
  }
  return rig->controller().modes().phase() == phase;
}

class WbcThreeLegTest : public ::testing::TestWithParam<int> {};

TEST_P(WbcThreeLegTest, HoldsAFootUpTenSecondsWithTheComInsideThenPutsItDown) {
  const int leg = GetParam();
  const auto k = static_cast<std::size_t>(leg);
  WbcSimRig rig(20 + static_cast<std::uint64_t>(leg));
  rig.RunUntilWbc(1.5);
  const model::Vector3 p_start = rig.truth().p_WF[k];
  ASSERT_TRUE(rig.controller().modes().RequestLiftFoot(leg));
  ASSERT_TRUE(RunUntilPhase(&rig, LiftPhase::kHold, 5.0));
  const double ground = p_start.z();
  double min_margin = 1.0;
  double min_clearance = 1.0;
  double max_stance_slip = 0.0;
  std::array<model::Vector3, model::kNumLegs> stance_start = rig.truth().p_WF;
  int qp_failures = 0;
  rig.Run(10.0, [&] {
    min_margin = std::min(min_margin, rig.TrueSupportMargin(leg));
    min_clearance = std::min(min_clearance, rig.truth().p_WF[k].z() - ground);
    for (int other = 0; other < model::kNumLegs; ++other) {
      if (other == leg) continue;
      const auto o = static_cast<std::size_t>(other);
      max_stance_slip = std::max(max_stance_slip, (rig.truth().p_WF[o] - stance_start[o]).norm());
    }
    if (rig.controller().wbc_output().qp_status != QpStatus::kOk) ++qp_failures;
  });
  std::printf("leg %s held 10 s: min CoM margin %.1f mm, min foot clearance %.1f mm, max stance "
              "slip %.2f mm\n",
              std::string(model::LegName(leg)).c_str(), 1e3 * min_margin, 1e3 * min_clearance,
              1e3 * max_stance_slip);
  EXPECT_GT(min_margin, 0.02);
  EXPECT_GT(min_clearance, 0.05);
  // ODE's QuickStep (20 iterations) lets loaded feet creep about 1.5 mm/s; with 100 iterations
  // the creep is gone, so this bound is the simulator's, not the controller's.
  EXPECT_LT(max_stance_slip, 0.03);
  EXPECT_EQ(qp_failures, 0);
  EXPECT_EQ(rig.controller().modes().phase(), LiftPhase::kHold);

  ASSERT_TRUE(rig.controller().modes().RequestPutDown());
  ASSERT_TRUE(RunUntilPhase(&rig, LiftPhase::kNone, 5.0));
  rig.Run(1.0);
  EXPECT_EQ(rig.controller().modes().mode(), WbcMode::kStand);
  for (int other = 0; other < model::kNumLegs; ++other) {
    EXPECT_GT(rig.truth().f_WF[static_cast<std::size_t>(other)].z(), 0.1 * rig.weight()) << "leg " << other;
  }
  EXPECT_LT((rig.truth().p_WF[k] - p_start).head<2>().norm(), 0.03);
  EXPECT_LT(rig.truth().v_WB.norm(), 0.02);
}

INSTANTIATE_TEST_SUITE_P(EveryLeg, WbcThreeLegTest, ::testing::Values(0, 1, 2, 3),
                         [](const ::testing::TestParamInfo<int>& leg_param) {
                           return std::string(model::LegName(leg_param.param));
                         });

// Foot drop: the held foot is lowered onto the ground and pressed. "Touch-down" is the first
// sample from which ODE's normal force on the foot stays above the detector's threshold (the
// foot first touches with a light load); the detector must report contact at most 3 samples
// after it, and never before the foot touches at all.
TEST(WbcFootDropTest, ContactDetectedWithinThreeSamplesOfTouchDown) {
  constexpr int kLeg = 2;  // RR
  WbcSimRig rig(31);
  rig.RunUntilWbc(1.5);
  ASSERT_TRUE(rig.controller().modes().RequestLiftFoot(kLeg));
  ASSERT_TRUE(RunUntilPhase(&rig, LiftPhase::kHold, 5.0));
  rig.Run(1.0);
  ASSERT_FALSE(rig.controller().estimate().in_contact[kLeg]);
  ASSERT_TRUE(rig.controller().modes().RequestPutDown());
  const double threshold = testing::TestControllerConfig().controller.estimation.contact_force_threshold_n;
  long first_touch = -1;     // first sample with a contact point at all
  long truth_above = -1;     // start of the last run of samples over the threshold
  long detected = -1;
  for (long i = 0; i < 750 && detected < 0; ++i) {
    rig.Cycle();
    // Judged on the truth this cycle's measurement sampled.
    const sim::RobotTruth& truth = rig.measured_truth();
    if (first_touch < 0 && truth.foot_contacts[kLeg] > 0) first_touch = rig.cycles();
    if (truth.f_WF[kLeg].z() > threshold) {
      if (truth_above < 0) truth_above = rig.cycles();
    } else {
      truth_above = -1;
    }
    if (rig.controller().estimate().in_contact[kLeg]) detected = rig.cycles();
  }
  std::printf("foot drop: first contact point at cycle %ld, ODE force over %.0f N from cycle %ld, "
              "detected at cycle %ld (%ld samples after)\n",
              first_touch, threshold, truth_above, detected, detected - truth_above);
  ASSERT_GE(detected, 0);
  ASSERT_GE(first_touch, 0);
  EXPECT_GE(detected, first_touch);
  ASSERT_GE(truth_above, 0);
  EXPECT_LE(detected - truth_above, 3);
}

}  // namespace
}  // namespace surefoot::wbc
