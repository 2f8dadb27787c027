// The stand controller's Step (a real-time call) allocates nothing (a counting operator new).

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "sim/stand_controller.h"
#include "tests/sim/alloc_counter.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::sim {
namespace {

TEST(StandControllerAllocTest, StepAllocatesNothing) {
  StandController controller(testing::Aliengo(), config::StandUpConfig{},
                             model::NominalStanceJoints());
  hal::RobotState state;
  for (hal::JointState& joint : state.joints) joint.position = 0.1;
  controller.Reset(state);
  hal::RobotCommand command;
  const long before = surefoot::testing::AllocationCount();
  for (int cycle = 0; cycle < 1000; ++cycle) {
    controller.Step(std::chrono::milliseconds(4 * cycle), state, &command);
  }
  EXPECT_EQ(surefoot::testing::AllocationCount() - before, 0);
  EXPECT_EQ(command.joints[1].mode, hal::CommandMode::kPd);
}

}  // namespace
}  // namespace surefoot::sim
