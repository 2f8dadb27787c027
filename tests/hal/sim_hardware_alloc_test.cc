// SimHardware's real-time calls, Read and Write, allocate nothing (tests/testing/counting_new.h).

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/counting_new.h"

namespace surefoot::sim {
namespace {

TEST(SimHardwareAllocTest, ReadAndWriteAllocateNothing) {
  testing::FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Activate(), hal::TransitionStatus::kOk);
  hal::RobotState state;
  hal::RobotCommand command;
  for (hal::JointCommand& joint : command.joints) joint.mode = hal::CommandMode::kDamping;
  command.joints[0].torque = std::nan("");  // the refusal path too
  const long before = g_news.load();
  for (int cycle = 0; cycle < 1000; ++cycle) {
    rig.hardware.Read(&state);
    rig.hardware.Write(command);
  }
  EXPECT_EQ(g_news.load() - before, 0);
}

}  // namespace
}  // namespace surefoot::sim
