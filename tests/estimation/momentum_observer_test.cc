// MomentumObserver on synthetic static cases of the Aliengo model: the residual follows a
// constant external generalised force as a first-order lag of gain K, and its split puts stance
// legs' joint residuals into contact forces and the rest of the base rows into the external
// wrench.

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "estimation/momentum_observer.h"
#include "model/algorithms.h"
#include "tests/wbc/wbc_test_util.h"

namespace surefoot::estimation {
namespace {

using wbc::testing::Aliengo;

constexpr double kGain = 50.0;
constexpr double kDt = 0.004;

struct StaticRobot {
  StaticRobot() : data(Aliengo()) {
    config.q = model::NominalStanceJoints();
    config.X_WB.translation().z() = 0.4;
    model::CalcForwardKinematics(Aliengo(), config, &data);
    model::CalcFootJacobians(Aliengo(), config, &data);
    model::CalcMassMatrix(Aliengo(), config, &data);
    M = data.M;
    h = model::CalcNonlinearEffects(Aliengo(), config, v, model::kGravity_W, &data);
    J_WF = data.J_WF;
  }
  model::Configuration config;
  model::RobotData data;
  model::Matrix18 M;
  model::Vector18 v = model::Vector18::Zero();
  model::Vector18 h;
  std::array<model::Matrix3x18, model::kNumLegs> J_WF;
};

TEST(MomentumObserverTest, ResidualIsAFirstOrderLagOfTheExternalForce) {
  // The robot held at rest in the air with its joints carrying their own weight: the external
  // generalised force is the base rows of h (the hand holding the trunk).
  StaticRobot robot;
  const model::Vector12 tau = robot.h.tail<12>();
  MomentumObserver observer(kGain);
  observer.Reset(robot.M, robot.v);
  const std::array<bool, model::kNumLegs> swing{false, false, false, false};
  for (int k = 1; k <= 20; ++k) {
    observer.Update(kDt, robot.M, robot.v, robot.h, tau, robot.J_WF, model::Matrix3::Identity(), swing);
    const double expected = 1.0 - std::pow(1.0 - kGain * kDt, k);
    EXPECT_NEAR(observer.residual()[2], expected * robot.h[2], 1e-9 * robot.h[2]) << "step " << k;
  }
}

TEST(MomentumObserverTest, HeldRobotShowsItsWeightAsTheExternalForceOnTheBase) {
  StaticRobot robot;
  const model::Vector12 tau = robot.h.tail<12>();
  MomentumObserver observer(kGain);
  observer.Reset(robot.M, robot.v);
  const std::array<bool, model::kNumLegs> swing{false, false, false, false};
  for (int k = 0; k < 200; ++k) {
    observer.Update(kDt, robot.M, robot.v, robot.h, tau, robot.J_WF, model::Matrix3::Identity(), swing);
  }
  const double weight = Aliengo().total_mass() * 9.81;
  EXPECT_NEAR(observer.estimate().wrench_W[2], weight, 1e-6 * weight);
  EXPECT_NEAR(observer.estimate().wrench_W.head<2>().norm(), 0.0, 1e-6 * weight);
  for (const auto& tau_leg : observer.estimate().tau_leg) EXPECT_LT(tau_leg.norm(), 1e-9);
}

TEST(MomentumObserverTest, StanceLegsCarryTheContactForcesAndLeaveNoBaseWrench) {
  // Standing at rest: least-norm foot forces f balance the base rows, and the joints apply
  // tau = h_q - J_q^T f; the observer must find f at the feet and nothing else on the base.
  StaticRobot robot;
  Eigen::Matrix<double, 12, 18> J;
  for (int leg = 0; leg < model::kNumLegs; ++leg) J.middleRows<3>(3 * leg) = robot.J_WF[static_cast<std::size_t>(leg)];
  const Eigen::Matrix<double, 6, 12> A = J.leftCols<6>().transpose();
  const model::Vector12 f = A.transpose() * (A * A.transpose()).ldlt().solve(robot.h.head<6>());
  const model::Vector12 tau = robot.h.tail<12>() - J.rightCols<12>().transpose() * f;
  MomentumObserver observer(kGain);
  observer.Reset(robot.M, robot.v);
  const std::array<bool, model::kNumLegs> stance{true, true, true, true};
  for (int k = 0; k < 200; ++k) {
    observer.Update(kDt, robot.M, robot.v, robot.h, tau, robot.J_WF, model::Matrix3::Identity(), stance);
  }
  EXPECT_LT(observer.estimate().wrench_B.norm(), 1e-6);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    EXPECT_LT((observer.estimate().f_WF[static_cast<std::size_t>(leg)] - f.segment<3>(3 * leg)).norm(), 1e-6)
        << "leg " << leg;
  }
}

TEST(MomentumObserverTest, RefusesAGainOutOfRange) {
  try {
    MomentumObserver observer(-1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "momentum observer: estimation.momentum_observer_gain = -1 is out of range "
                 "(allowed (0, 1000])");
  }
}

}  // namespace
}  // namespace surefoot::estimation
