// SimHardware's real-time calls, Read and Write, allocate nothing (a counting operator new).

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "tests/sim/alloc_counter.h"
#include "tests/sim/sim_test_util.h"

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
  const long before = surefoot::testing::AllocationCount();
  for (int cycle = 0; cycle < 1000; ++cycle) {
    rig.hardware.Read(&state);
    rig.hardware.Write(command);
  }
  EXPECT_EQ(surefoot::testing::AllocationCount() - before, 0);
}

}  // namespace
}  // namespace surefoot::sim
