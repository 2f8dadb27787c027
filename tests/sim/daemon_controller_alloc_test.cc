// The daemon controller's Step (the lock-step rt cycle, a real-time call) allocates nothing
// (tests/testing/counting_new.h).

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "sim/daemon_controller.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/counting_new.h"

namespace surefoot::sim {
namespace {

TEST(DaemonControllerAllocTest, StepAllocatesNothing) {
  DaemonController controller(testing::Aliengo(), testing::RobotConfig(),
                              testing::ControllerConfig(), 9.81);
  hal::RobotState state;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int j = 0; j < 12; ++j) {
    state.joints[static_cast<std::size_t>(j)] = hal::JointState{q[j], 0.0, 0.0, 40.0, 0};
  }
  state.imu = hal::ImuState{{1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 9.81}, true};
  controller.Reset(state);
  hal::RobotCommand command;
  const long before = g_news.load();
  for (int cycle = 1; cycle <= 1000; ++cycle) {
    state.stamp = std::chrono::milliseconds(4 * cycle);
    controller.Step(state.stamp, state, &command);
  }
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_EQ(controller.state().mode, daemon::ControlMode::kStanding);
  EXPECT_EQ(command.joints[1].mode, hal::CommandMode::kPd);
}

}  // namespace
}  // namespace surefoot::sim
