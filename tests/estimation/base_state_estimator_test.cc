// BaseStateEstimator on synthetic motions of the Aliengo model: the base moving at constant
// velocity over four fixed feet (joint angles from the leg IK), and standing still with a biased
// accelerometer.

#include <array>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "estimation/base_state_estimator.h"
#include "model/algorithms.h"
#include "tests/wbc/wbc_test_util.h"

namespace surefoot::estimation {
namespace {

using wbc::testing::Aliengo;

constexpr double kDt = 0.004;
constexpr std::array<bool, model::kNumLegs> kAllStance{true, true, true, true};

// Joint angles and rates of a level base at p_WB moving at v_WB over the fixed feet p_WF.
void CalcJoints(const std::array<model::Vector3, model::kNumLegs>& p_WF, const model::Vector3& p_WB,
                const model::Vector3& v_WB, model::Vector12* q, model::Vector12* qd) {
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    model::Vector3 q_leg;
    ASSERT_EQ(model::SolveLegInverseKinematics(Aliengo(), leg, p_WF[static_cast<std::size_t>(leg)] - p_WB, &q_leg),
              model::IkStatus::kOk);
    q->segment<3>(3 * leg) = q_leg;
    // The foot is still in W: J qd = -v in B (= W, the base level).
    qd->segment<3>(3 * leg) = model::CalcLegJacobian(Aliengo(), leg, q_leg).inverse() * (-v_WB);
  }
}

std::array<model::Vector3, model::kNumLegs> NominalFeet(const model::Vector3& p_WB) {
  std::array<model::Vector3, model::kNumLegs> p_WF;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    p_WF[static_cast<std::size_t>(leg)] = p_WB + model::CalcLegFootPosition(Aliengo(), leg, q.segment<3>(3 * leg));
  }
  return p_WF;
}

TEST(BaseStateEstimatorTest, TracksABaseMovingOverFixedFeet) {
  const model::Vector3 p0(0.0, 0.0, 0.40);
  const model::Vector3 v(0.05, -0.03, 0.01);
  const auto p_WF = NominalFeet(p0);
  BaseStateEstimator filter(Aliengo());
  model::Vector12 q = model::NominalStanceJoints();
  model::Vector12 qd = model::Vector12::Zero();
  filter.Reset(p0, model::Matrix3::Identity(), q);
  const model::Vector3 specific_force(0.0, 0.0, 9.81);  // constant velocity: only gravity
  for (int k = 1; k <= 250; ++k) {
    const model::Vector3 p_WB = p0 + k * kDt * v;
    CalcJoints(p_WF, p_WB, v, &q, &qd);
    filter.Update(kDt, model::Matrix3::Identity(), model::Vector3::Zero(), specific_force, q, qd, kAllStance);
  }
  EXPECT_LT((filter.state().v_WB - v).norm(), 1e-3);
  EXPECT_LT((filter.state().X_WB.translation() - (p0 + 250 * kDt * v)).norm(), 2e-3);
}

TEST(BaseStateEstimatorTest, StandingStillWithAnAccelerometerBiasKeepsTheVelocityNearZero) {
  const model::Vector3 p0(0.0, 0.0, 0.40);
  BaseStateEstimator filter(Aliengo());
  const model::Vector12 q = model::NominalStanceJoints();
  filter.Reset(p0, model::Matrix3::Identity(), q);
  const model::Vector3 biased(0.05, -0.05, 9.86);
  for (int k = 0; k < 1250; ++k) {
    filter.Update(kDt, model::Matrix3::Identity(), model::Vector3::Zero(), biased, q,
                  model::Vector12::Zero(), kAllStance);
  }
  EXPECT_LT(filter.state().v_WB.norm(), 0.01);
  EXPECT_LT((filter.state().X_WB.translation() - p0).norm(), 0.005);
}

TEST(BaseStateEstimatorTest, RefusesANonPositiveNoiseFigure) {
  config::BaseStateFilterConfig settings;
  settings.kinematics_noise_m = 0.0;
  try {
    BaseStateEstimator filter(Aliengo(), settings);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "base state estimator: kinematics_noise_m = 0 is out of range (allowed > 0)");
  }
}

}  // namespace
}  // namespace surefoot::estimation
