// Estimation in the simulator with the WBC running: the momentum observer against a known force
// on the trunk, and the base state filter's velocity against ground truth while the robot shifts
// its weight and steps (lifts a foot and puts it down).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/integration/wbc_sim_rig.h"

namespace surefoot::wbc {
namespace {

using testing::WbcSimRig;

TEST(WbcEstimationTest, MomentumObserverEstimatesAKnownTrunkForceWithinTenPercent) {
  // N, in W, at the trunk's centre of mass: 78 N, a third of the weight, pushing sideways and down
  // (a payload). The estimate wanders by a few N at rest (joint friction the torque sensors do not
  // see), which sets how small a force can be judged to 10 %.
  const model::Vector3 force(40.0, -30.0, -60.0);
  WbcSimRig rig(51);
  rig.RunUntilWbc(1.0);
  rig.SetTrunkForce(force);
  rig.Run(1.0);  // the observer (1/K = 20 ms) and the WBC settle
  model::Vector3 sum = model::Vector3::Zero();
  double worst = 0.0;
  int n = 0;
  rig.Run(1.0, [&] {
    const model::Vector3 estimate = rig.controller().estimate().external.wrench_W.head<3>();
    sum += estimate;
    worst = std::max(worst, (estimate - force).norm());
    ++n;
  });
  const model::Vector3 mean = sum / n;
  std::printf("trunk force (%.0f, %.0f, %.0f) N: observer mean (%.1f, %.1f, %.1f) N, error %.2f N "
              "(%.1f %%), worst sample %.1f N\n",
              force.x(), force.y(), force.z(), mean.x(), mean.y(), mean.z(), (mean - force).norm(),
              100.0 * (mean - force).norm() / force.norm(), worst);
  EXPECT_LT((mean - force).norm(), 0.1 * force.norm());
}

TEST(WbcEstimationTest, BaseVelocityFollowsGroundTruthWhileShiftingAndStepping) {
  WbcSimRig rig(52);
  rig.RunUntilWbc(1.0);
  double sum_sq = 0.0;
  double worst = 0.0;
  double peak_speed = 0.0;
  int n = 0;
  const auto record = [&] {
    const model::Vector3 error = rig.controller().estimate().base.v_WB - rig.measured_truth().v_WB;
    sum_sq += error.squaredNorm();
    worst = std::max(worst, error.norm());
    peak_speed = std::max(peak_speed, rig.truth().v_WB.norm());
    ++n;
  };
  for (int leg : {0, 3}) {  // FR, then RL: the CoM shifts forward-left, then back-left
    ASSERT_TRUE(rig.controller().modes().RequestLiftFoot(leg));
    while (rig.controller().modes().phase() != LiftPhase::kHold && rig.cycles() < 20000) {
      rig.Cycle();
      record();
    }
    rig.Run(0.5, record);
    ASSERT_TRUE(rig.controller().modes().RequestPutDown());
    while (rig.controller().modes().mode() != WbcMode::kStand && rig.cycles() < 20000) {
      rig.Cycle();
      record();
    }
  }
  const double rms = std::sqrt(sum_sq / n);
  std::printf("base velocity over %.1f s of shifting and stepping: rms error %.4f m/s, max %.4f "
              "m/s (true speed up to %.3f m/s)\n",
              n / 250.0, rms, worst, peak_speed);
  EXPECT_LT(rms, 0.02);
  EXPECT_LT(worst, 0.08);
}

}  // namespace
}  // namespace surefoot::wbc
