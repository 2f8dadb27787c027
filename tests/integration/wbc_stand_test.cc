// The WBC standing in the simulator: it holds the nominal height, its contact-force estimates
// agree with ODE's, and it recovers from a lateral push.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/integration/wbc_sim_rig.h"

namespace surefoot::wbc {
namespace {

using testing::WbcSimRig;

TEST(WbcStandTest, HoldsTheNominalHeightWithinOneCentimetre) {
  WbcSimRig rig(11);
  rig.RunUntilWbc(1.5);  // the height transition (1 s) is over
  const double nominal = testing::TestControllerConfig().controller.gait.nominal_height_m;
  double worst = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  rig.Run(3.0, [&] {
    const double error = rig.truth().X_WB.translation().z() - nominal;
    worst = std::max(worst, std::abs(error));
    sum_sq += error * error;
    ++n;
  });
  std::printf("stand: height error max %.2f mm, rms %.2f mm over 3 s (nominal %.3f m)\n",
              1e3 * worst, 1e3 * std::sqrt(sum_sq / n), nominal);
  EXPECT_LT(worst, 0.01);
  EXPECT_EQ(rig.controller().wbc_output().qp_status, QpStatus::kOk);
}

TEST(WbcStandTest, ContactForceEstimatesWithinTenPercentOfWeight) {
  WbcSimRig rig(12);
  rig.RunUntilWbc(1.5);
  double worst = 0.0;
  double sum = 0.0;
  int n = 0;
  rig.Run(2.0, [&] {
    const estimation::EstimatedState& estimate = rig.controller().estimate();
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      const auto k = static_cast<std::size_t>(leg);
      const double error = (estimate.f_WF[k] - rig.measured_truth().f_WF[k]).norm();
      worst = std::max(worst, error);
      sum += error;
      ++n;
    }
  });
  std::printf("stand: contact force error per foot max %.2f N, mean %.2f N (m g = %.1f N)\n", worst,
              sum / n, rig.weight());
  EXPECT_LT(worst, 0.1 * rig.weight());
}

TEST(WbcStandTest, RecoversFromALateralPush) {
  // 150 N for 0.1 s on the trunk: an impulse of 15 N s along y (0.7 m/s for the 21.5 kg robot).
  constexpr double kForce = 150.0;
  constexpr double kDuration = 0.1;
  WbcSimRig rig(13);
  rig.RunUntilWbc(1.5);
  const model::Vector3 start = rig.truth().X_WB.translation();
  rig.SetTrunkForce(model::Vector3(0.0, kForce, 0.0));
  rig.Run(kDuration);
  rig.SetTrunkForce(model::Vector3::Zero());
  double max_deviation = 0.0;
  double max_tilt = 0.0;
  double min_height = 1.0;
  rig.Run(2.5, [&] {
    max_deviation = std::max(max_deviation, (rig.truth().X_WB.translation() - start).head<2>().norm());
    max_tilt = std::max(max_tilt, std::acos(std::clamp(rig.truth().X_WB.linear()(2, 2), -1.0, 1.0)));
    min_height = std::min(min_height, rig.truth().X_WB.translation().z());
  });
  const double final_deviation = (rig.truth().X_WB.translation() - start).head<2>().norm();
  std::printf("push %.1f N s: max deviation %.1f mm, after 2.5 s %.1f mm, max tilt %.2f deg, "
              "min height %.3f m, speed %.3f m/s\n",
              kForce * kDuration, 1e3 * max_deviation, 1e3 * final_deviation,
              max_tilt * 180.0 / 3.14159265358979, min_height, rig.truth().v_WB.norm());
  EXPECT_GT(min_height, 0.3);
  EXPECT_LT(max_tilt, 0.2);
  EXPECT_LT(rig.truth().v_WB.norm(), 0.02);
  EXPECT_EQ(rig.truth().trunk_contacts, 0);
  for (int leg = 0; leg < model::kNumLegs; ++leg) EXPECT_GT(rig.truth().foot_contacts[static_cast<std::size_t>(leg)], 0);
}

}  // namespace
}  // namespace surefoot::wbc
