// Commands over DDS reach the daemon's real rt loop (RtScheduler and RtCycle on FakeHardware,
// rt_wiring.h) only as validated plain values: stand stands the robot up, an e-stop latches in
// the rt loop, a refused command changes nothing there.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "tests/dds/dds_test_env.h"
#include "tests/dds/rt_wiring.h"
#include "tests/dds/test_operator.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout = seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

class RtWiringTest : public ::testing::Test {
 protected:
  RtWiringTest() : daemon_domain_(1), operator_domain_(2) {
    BridgeConfig config;
    config.robot = dds::testing::UniqueRobotName("rt");
    config.domain = daemon_domain_.id();
    config.log = false;
    bridge_ = std::make_unique<DdsBridge>(config, rig_.Hooks());
    bridge_->Start();
    operator_ = std::make_unique<dds::testing::TestOperator>(operator_domain_.id(), config.robot);
    EXPECT_TRUE(operator_->Connect());
  }

  dds::testing::LoopbackDomain daemon_domain_;
  dds::testing::LoopbackDomain operator_domain_;
  testing::RtRig rig_;
  std::unique_ptr<DdsBridge> bridge_;
  std::unique_ptr<dds::testing::TestOperator> operator_;
};

TEST_F(RtWiringTest, StandOverDdsStandsTheRtLoopUp) {
  const auto reply = operator_->Send(surefoot_CMD_STAND);
  ASSERT_TRUE(reply.has_value());
  ASSERT_TRUE(reply->accepted) << reply->text;
  EXPECT_TRUE(Eventually([&] { return rig_.State().mode == ControlMode::kStanding; }));
  const auto telemetry = operator_->WaitForTelemetry([&](const surefoot_Telemetry& t) {
    return t.mode == surefoot_MODE_STANDING && t.applied_command_id == reply->command_id;
  });
  EXPECT_TRUE(telemetry.has_value());
}

TEST_F(RtWiringTest, EStopOverDdsLatchesInTheRtLoop) {
  ASSERT_TRUE(operator_->Send(surefoot_CMD_STAND).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return rig_.State().mode == ControlMode::kStanding; }));
  ASSERT_TRUE(operator_->Send(surefoot_CMD_ESTOP).value_or(surefoot_Reply{}).accepted);
  EXPECT_TRUE(Eventually([&] {
    const DaemonState state = rig_.State();
    return state.safety.damping && (state.safety.faults & FaultBit(Fault::kEStop)) != 0;
  }));
  const auto telemetry = operator_->WaitForTelemetry(
      [](const surefoot_Telemetry& t) { return t.mode == surefoot_MODE_FAULT; });
  ASSERT_TRUE(telemetry.has_value());
  EXPECT_STREQ(telemetry->fault_text, "e-stop");
}

TEST_F(RtWiringTest, ResetOverDdsClearsTheEStop) {
  ASSERT_TRUE(operator_->Send(surefoot_CMD_ESTOP).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return rig_.State().safety.damping; }));
  // Reset is allowed once the bridge sees the fault (in its snapshot, as telemetry shows).
  ASSERT_TRUE(operator_->WaitForTelemetry([](const surefoot_Telemetry& t) {
    return t.mode == surefoot_MODE_FAULT;
  }).has_value());
  const auto reply = operator_->Send(surefoot_CMD_RESET);
  ASSERT_TRUE(reply.has_value());
  ASSERT_TRUE(reply->accepted) << reply->text;
  EXPECT_TRUE(Eventually([&] { return !rig_.State().safety.damping; }));
}

TEST_F(RtWiringTest, RefusedCommandLeavesTheRtLoopAlone) {
  const std::uint64_t intent_before = rig_.State().applied_intent;
  const auto reply = operator_->Send(surefoot_CMD_RESET);  // nothing latched
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->reason, surefoot_REASON_ILLEGAL_TRANSITION);
  std::this_thread::sleep_for(milliseconds(100));  // five supervisor periods
  const DaemonState state = rig_.State();
  EXPECT_EQ(state.applied_intent, intent_before);
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_FALSE(state.safety.damping);
}

}  // namespace
}  // namespace surefoot::daemon
