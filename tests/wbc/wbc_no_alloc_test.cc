// Proves that the rt-loop parts allocate nothing per cycle: Estimator::Update (contact forces,
// detector, Kalman filter, momentum observer, surface normal), BalanceModes::Update and
// WholeBodyController::Update (QP included). This executable compiles the model, estimation and
// WBC sources itself with EIGEN_RUNTIME_NO_MALLOC and assertions on (see CMakeLists.txt), so that
// an Eigen heap allocation aborts; a counting operator new catches every other one.

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "estimation/estimator.h"
#include "tests/wbc/wbc_test_util.h"
#include "wbc/balance_modes.h"
#include "wbc/wbc_rt_controller.h"
#include "wbc/whole_body_controller.h"

#include "tests/testing/counting_new.h"

namespace surefoot::wbc {
namespace {

using testing::Aliengo;

// The measurement of a robot standing still at the nominal stance, with joint torques `tau`.
hal::RobotState MeasuredStanding(std::chrono::nanoseconds stamp, const model::Vector12& tau) {
  hal::RobotState state;
  state.stamp = stamp;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int j = 0; j < model::kNumJoints; ++j) {
    state.joints[static_cast<std::size_t>(j)] = hal::JointState{q[j], 0.0, tau[j], 30.0, hal::kJointOk};
  }
  state.imu.quaternion_WB = {1.0, 0.0, 0.0, 0.0};
  state.imu.gyro_B = {0.001, -0.002, 0.0};
  state.imu.accel_B = {0.0, 0.0, 9.81};
  state.imu.valid = true;
  return state;
}

TEST(WbcNoAllocationTest, EstimationModesAndWbcAllocateNothingPerCycle) {
  const config::ControllerConfig config =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  estimation::Estimator estimator(Aliengo(), config.estimation);
  WholeBodyController wbc(Aliengo(), config.wbc);
  BalanceModes modes(Aliengo(), config.balance, config.gait.nominal_height_m);
  model::Vector12 tau = model::Vector12::Zero();
  constexpr std::chrono::nanoseconds kPeriod{4'000'000};
  std::chrono::nanoseconds stamp{0};
  estimator.Reset(MeasuredStanding(stamp, tau), true);
  modes.Start(estimator.estimate());

  int cycles = 0;
  int qp_solved = 0;
  NoAllocationScope scope;
  // Stand, then the whole three-leg sequence (shift, unload, lift, hold, lower, reload, back).
  for (int i = 0; i < 2500; ++i) {
    stamp += kPeriod;
    if (i == 250) modes.RequestLiftFoot(1);
    if (i == 1000) modes.RequestPutDown();
    const estimation::EstimatedState& estimate =
        estimator.Update(MeasuredStanding(stamp, tau), modes.planned_stance());
    const WbcReference& reference = modes.Update(estimate, wbc.output());
    const WbcOutput& output = wbc.Update(estimate, reference);
    tau = output.tau;
    qp_solved += output.qp_status == QpStatus::kOk ? 1 : 0;
    ++cycles;
  }
  EXPECT_EQ(scope.news(), 0);
  EXPECT_EQ(cycles, 2500);
  EXPECT_GT(qp_solved, 2000);  // the QP ran (and mostly solved) on every path above
  EXPECT_EQ(modes.mode(), WbcMode::kStand);  // the sequence went all the way round
}

TEST(WbcNoAllocationTest, RtControllerStartAndStepAllocateNothing) {
  const config::ControllerConfig config =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  WbcRtController controller(Aliengo(), config);
  model::Vector12 tau = model::Vector12::Zero();
  constexpr std::chrono::nanoseconds kPeriod{4'000'000};
  std::chrono::nanoseconds stamp{0};
  hal::RobotCommand command;
  int commanded = 0;
  NoAllocationScope scope;
  ASSERT_TRUE(controller.Start(MeasuredStanding(stamp, tau)));
  for (int i = 0; i < 500; ++i) {
    stamp += kPeriod;
    if (controller.Step(MeasuredStanding(stamp, tau), &command)) ++commanded;
    for (int j = 0; j < model::kNumJoints; ++j) tau[j] = command.joints[static_cast<std::size_t>(j)].torque;
  }
  EXPECT_EQ(scope.news(), 0);
  EXPECT_EQ(commanded, 500);
}

}  // namespace
}  // namespace surefoot::wbc
