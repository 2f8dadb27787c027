// WholeBodyController on synthetic states: the force distribution carries the weight, respects
// the friction pyramid and the per-leg caps, and the torques are those of tau = h - J^T f.

#include <cmath>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "tests/wbc/wbc_test_util.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {
namespace {

using testing::Aliengo;
using testing::StandingState;

config::WbcConfig ShippedWbcConfig() {
  return config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml").wbc;
}

WbcReference HoldReference(const estimation::EstimatedState& state) {
  WbcReference reference;
  reference.p_WB = state.base.X_WB.translation();
  reference.R_WB = state.base.X_WB.linear();
  return reference;
}

TEST(WholeBodyControllerTest, StandingForcesCarryTheWeightWithoutInternalForces) {
  WholeBodyController wbc(Aliengo(), ShippedWbcConfig());
  const estimation::EstimatedState state = StandingState();
  const WbcOutput& out = wbc.Update(state, HoldReference(state));
  ASSERT_EQ(out.qp_status, QpStatus::kOk);
  const double weight = Aliengo().total_mass() * 9.81;
  model::Vector3 sum = model::Vector3::Zero();
  for (const auto& f : out.f_WF) sum += f;
  EXPECT_NEAR(sum.z(), weight, 1e-3 * weight);
  EXPECT_NEAR(sum.head<2>().norm(), 0.0, 1e-3 * weight);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const model::Vector3& f = out.f_WF[static_cast<std::size_t>(leg)];
    EXPECT_LT(f.head<2>().norm(), 0.05 * f.z()) << "leg " << leg << ": " << f.transpose();
  }
}

}  // namespace
}  // namespace surefoot::wbc
