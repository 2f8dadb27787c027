// BalanceModes on a synthetic standing estimate: the three-leg sequence's references (the CoM
// moved inside the support triangle with the margin, the leg unloaded, then swung), and the
// requests each mode accepts.

#include <chrono>
#include <stdexcept>

#include <gtest/gtest.h>

#include "model/support_polygon.h"
#include "tests/wbc/wbc_test_util.h"
#include "wbc/balance_modes.h"

namespace surefoot::wbc {
namespace {

using testing::Aliengo;
using testing::ShippedConfig;
using testing::StandingState;

BalanceModes ShippedModes() {
  return BalanceModes(Aliengo(), ShippedConfig().balance, ShippedConfig().gait.nominal_height_m);
}

// Advances `state`'s stamp by `seconds` in 4 ms cycles, updating `modes` each cycle.
void Advance(BalanceModes* modes, estimation::EstimatedState* state, double seconds) {
  const WbcOutput last;
  for (int i = 0; i < static_cast<int>(seconds * 250.0 + 0.5); ++i) {
    state->stamp += std::chrono::milliseconds(4);
    modes->Update(*state, last);
  }
}

TEST(BalanceModesTest, ShiftMovesTheComTargetInsideTheTriangleWithTheMargin) {
  BalanceModes modes = ShippedModes();
  estimation::EstimatedState state = StandingState();
  modes.Start(state);
  ASSERT_TRUE(modes.RequestLiftFoot(0));
  Advance(&modes, &state, 0.004);
  ASSERT_EQ(modes.phase(), LiftPhase::kShiftCom);
  Advance(&modes, &state, 0.996);  // the end of the shift: the reference is at its target
  const Eigen::Vector2d com_target =
      state.p_WCm.head<2>() + (modes.reference().p_WB - state.base.X_WB.translation()).head<2>();
  const model::Triangle2 others{state.p_WF[1].head<2>(), state.p_WF[2].head<2>(), state.p_WF[3].head<2>()};
  EXPECT_NEAR(model::CalcSupportMargin(others, com_target), ShippedConfig().balance.com_margin_m, 1e-6);
}

TEST(BalanceModesTest, LegIsUnloadedBeforeItSwings) {
  BalanceModes modes = ShippedModes();
  estimation::EstimatedState state = StandingState();
  modes.Start(state);
  ASSERT_TRUE(modes.RequestLiftFoot(2));
  Advance(&modes, &state, 1.1);
  ASSERT_EQ(modes.phase(), LiftPhase::kUnload);
  EXPECT_TRUE(modes.reference().stance[2]);
  Advance(&modes, &state, 0.3);
  EXPECT_EQ(modes.phase(), LiftPhase::kLift);
  EXPECT_FALSE(modes.reference().stance[2]);
  Advance(&modes, &state, 0.6);
  EXPECT_EQ(modes.phase(), LiftPhase::kHold);
  EXPECT_NEAR(modes.reference().p_WF[2].z() - state.p_WF[2].z(), ShippedConfig().balance.lift_height_m, 1e-9);
}

TEST(BalanceModesTest, RequestsAreTakenOnlyInTheirModes) {
  BalanceModes modes = ShippedModes();
  estimation::EstimatedState state = StandingState();
  modes.Start(state);
  EXPECT_FALSE(modes.RequestPutDown());  // nothing is lifted
  EXPECT_FALSE(modes.RequestLiftFoot(4));
  ASSERT_TRUE(modes.RequestLiftFoot(1));
  EXPECT_FALSE(modes.RequestLiftFoot(2));  // one foot at a time
  EXPECT_FALSE(modes.RequestTrack());
}

TEST(BalanceModesTest, RefusesAStandHeightOutOfRange) {
  try {
    BalanceModes modes(Aliengo(), ShippedConfig().balance, 0.9);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "balance modes: stand_height_m = 0.9 is out of range (allowed (0.1, 0.7))");
  }
}

}  // namespace
}  // namespace surefoot::wbc
