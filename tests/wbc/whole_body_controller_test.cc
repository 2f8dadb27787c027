// WholeBodyController on synthetic states: the force distribution carries the weight, respects
// the friction pyramid and the per-leg caps, and the torques are those of tau = h - J^T f.

#include <cmath>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "estimation/contact_jacobians.h"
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

TEST(WholeBodyControllerTest, LegCapBoundsTheLegsNormalForce) {
  WholeBodyController wbc(Aliengo(), ShippedWbcConfig());
  const estimation::EstimatedState state = StandingState();
  WbcReference reference = HoldReference(state);
  reference.max_normal_force_n[2] = 20.0;
  const WbcOutput& out = wbc.Update(state, reference);
  ASSERT_EQ(out.qp_status, QpStatus::kOk);
  EXPECT_LE(out.f_WF[2].z(), 20.0 + 1e-6);
  EXPECT_GT(out.f_WF[2].z(), 19.0);  // the weight wants more of it: the cap binds
}

TEST(WholeBodyControllerTest, ForcesStayInsideTheFrictionPyramid) {
  WholeBodyController wbc(Aliengo(), ShippedWbcConfig());
  const estimation::EstimatedState state = StandingState();
  WbcReference reference = HoldReference(state);
  reference.p_WB.y() += 0.3;  // a large sideways pull: friction has to bind
  const WbcOutput& out = wbc.Update(state, reference);
  ASSERT_EQ(out.qp_status, QpStatus::kOk);
  const double mu = ShippedWbcConfig().friction_coefficient / std::sqrt(2.0);
  for (const auto& f : out.f_WF) {
    EXPECT_LE(std::abs(f.x()), mu * f.z() + 1e-6);
    EXPECT_LE(std::abs(f.y()), mu * f.z() + 1e-6);
  }
}

TEST(WholeBodyControllerTest, StanceTorquesRealiseTheForcesAtTheContactPoints) {
  WholeBodyController wbc(Aliengo(), ShippedWbcConfig());
  const estimation::EstimatedState state = StandingState();
  const WbcOutput& out = wbc.Update(state, HoldReference(state));
  model::RobotData data(Aliengo());
  model::Configuration config{state.base.X_WB, state.q};
  model::CalcForwardKinematics(Aliengo(), config, &data);
  model::CalcFootJacobians(Aliengo(), config, &data);
  std::array<model::Matrix3x18, model::kNumLegs> J_WC;
  estimation::CalcContactJacobians(Aliengo(), data, model::Vector3::UnitZ(), &J_WC);
  const model::Vector18 h = model::CalcNonlinearEffects(Aliengo(), config, model::Vector18::Zero(),
                                                        model::kGravity_W, &data);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const model::Vector3 expected =
        h.segment<3>(6 + 3 * leg) - J_WC[k].block<3, 3>(0, 6 + 3 * leg).transpose() * out.f_WF[k];
    EXPECT_LT((out.tau.segment<3>(3 * leg) - expected).norm(), 1e-9) << "leg " << leg;
  }
}

TEST(WholeBodyControllerTest, SwingLegPullsTheFootTowardsItsTarget) {
  WholeBodyController wbc(Aliengo(), ShippedWbcConfig());
  const estimation::EstimatedState state = StandingState();
  WbcReference reference = HoldReference(state);
  reference.stance[0] = false;
  reference.p_WF[0] = state.p_WF[0] + model::Vector3(0.0, 0.0, 0.05);
  const WbcOutput& out = wbc.Update(state, reference);
  EXPECT_EQ(out.stance_legs, 3);
  EXPECT_EQ(out.f_WF[0], model::Vector3::Zero());
  // tau = h + J^T f: the impedance's force comes back as (J^T)^-1 (tau - h) = kp * 5 cm upward.
  model::RobotData data(Aliengo());
  model::Configuration config{state.base.X_WB, state.q};
  model::CalcForwardKinematics(Aliengo(), config, &data);
  model::CalcFootJacobians(Aliengo(), config, &data);
  const model::Vector18 h = model::CalcNonlinearEffects(Aliengo(), config, model::Vector18::Zero(),
                                                        model::kGravity_W, &data);
  const model::Matrix3 J = data.J_WF[0].block<3, 3>(0, 6);
  const model::Vector3 f = J.transpose().inverse() * (out.tau.head<3>() - h.segment<3>(6));
  EXPECT_LT((f - model::Vector3(0.0, 0.0, 0.05 * ShippedWbcConfig().kp_swing[2])).norm(), 1e-6);
}

// A stance foot whose ground gives way under its force (a foam block crushed under a probe's
// press) moves fast: its leg is braked with the swing damping towards zero foot velocity instead
// of pushing on into the gap. Below the release speed a stance foot keeps its contact force.
TEST(WholeBodyControllerTest, AStanceFootFasterThanTheReleaseSpeedIsBrakedNotPushed) {
  const config::WbcConfig config = ShippedWbcConfig();
  ASSERT_EQ(config.stance_release_speed_mps, 1.0);
  for (const double calf_rate : {8.0, 0.5}) {  // rad/s: the foot at about 2 m/s and 0.12 m/s
    WholeBodyController wbc(Aliengo(), config);
    estimation::EstimatedState state = StandingState();
    state.base.v[6 + 2] = calf_rate;  // FR's calf
    state.qd[2] = calf_rate;
    const WbcOutput& out = wbc.Update(state, HoldReference(state));
    model::RobotData data(Aliengo());
    model::Configuration q{state.base.X_WB, state.q};
    model::CalcForwardKinematics(Aliengo(), q, &data);
    model::CalcFootJacobians(Aliengo(), q, &data);
    const model::Vector18 h =
        model::CalcNonlinearEffects(Aliengo(), q, state.base.v, model::kGravity_W, &data);
    const model::Matrix3 J = data.J_WF[0].block<3, 3>(0, 6);
    const model::Vector3 v_WF = data.J_WF[0] * state.base.v;
    const model::Vector3 f = J.transpose().inverse() * (out.tau.head<3>() - h.segment<3>(6));
    if (calf_rate > 1.0) {
      ASSERT_GT(v_WF.norm(), 1.5);
      EXPECT_EQ(out.released_stance_feet, 1);
      // The leg's force on the foot is the damping's, -kd v (kd 20 N s/m on every axis).
      EXPECT_LT((f + config.kd_swing[0] * v_WF).norm(), 1e-6) << f.transpose();
    } else {
      ASSERT_LT(v_WF.norm(), 0.2);
      EXPECT_EQ(out.released_stance_feet, 0);
      // Pushing its share of the weight: the foot's force on the ground points down.
      EXPECT_GT(out.f_WF[0].z(), 20.0);
      EXPECT_LT(f.z(), -20.0);
    }
  }
}

TEST(WholeBodyControllerTest, RefusesAReleaseSpeedOutOfRange) {
  for (const double bad : {0.0, -1.0, 11.0, std::nan("")}) {
    config::WbcConfig config = ShippedWbcConfig();
    config.stance_release_speed_mps = bad;
    EXPECT_THROW(WholeBodyController(Aliengo(), config), std::invalid_argument) << bad;
  }
}

TEST(WholeBodyControllerTest, TorquesAreClampedToTheEffortLimits) {
  config::WbcConfig config = ShippedWbcConfig();
  config.torque_limit_fraction = 0.1;
  WholeBodyController wbc(Aliengo(), config);
  const estimation::EstimatedState state = StandingState();
  const WbcOutput& out = wbc.Update(state, HoldReference(state));
  EXPECT_GT(out.saturated_joints, 0);
  for (int j = 0; j < model::kNumJoints; ++j) {
    EXPECT_LE(std::abs(out.tau[j]), 0.1 * Aliengo().joint_limits(j).effort + 1e-12);
  }
}

TEST(WholeBodyControllerTest, RefusesMinimumAboveMaximumNormalForce) {
  config::WbcConfig config = ShippedWbcConfig();
  config.min_normal_force_n = 500.0;
  try {
    WholeBodyController wbc(Aliengo(), config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "whole-body controller: wbc.max_normal_force_n = 400 is out of range "
                           "(allowed > wbc.min_normal_force_n)");
  }
}

}  // namespace
}  // namespace surefoot::wbc
