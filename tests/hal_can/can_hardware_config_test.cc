// CanHardware's Init refuses bad bus and motor configuration with messages naming the field, the
// value and the allowed range; the lifecycle refuses transitions out of order. No CAN needed.

#include "hal/can/can_hardware.h"

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "tests/hal_can/test_config.h"

namespace surefoot::hal::can {
namespace {

using testing::OneBusConfig;

std::string InitError(const config::RobotConfig& config) {
  CanHardware hw(config);
  EXPECT_EQ(hw.Init(), TransitionStatus::kError);
  return hw.last_error();
}

::testing::AssertionResult Mentions(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not mention '" << part << "'";
}

TEST(CanHardwareInit, AcceptsTheTestConfig) {
  CanHardware hw(OneBusConfig("vcan0"));
  EXPECT_EQ(hw.Init(), TransitionStatus::kOk) << hw.last_error();
  EXPECT_EQ(hw.lifecycle(), Lifecycle::kUnconfigured);
}

TEST(CanHardwareInit, AcceptsTheShippedRobotConfig) {
  CanHardware hw(config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml"));
  EXPECT_EQ(hw.Init(), TransitionStatus::kOk) << hw.last_error();
}

TEST(CanHardwareInit, RefusesABusIndexOutOfRange) {
  auto config = OneBusConfig("vcan0");
  config.joints[4].bus = 7;
  EXPECT_TRUE(Mentions(InitError(config), "joints[4] (FL_thigh_joint).bus = 7; allowed: 0..0 (index into buses)"));
}

TEST(CanHardwareInit, RefusesAMotorIdTheReplyCannotCarry) {
  auto config = OneBusConfig("vcan0");
  config.joints[0].motor_id = 300;
  EXPECT_TRUE(Mentions(InitError(config), "joints[0] (FR_hip_joint).motor_id = 300; allowed: 1..255"));
}

TEST(CanHardwareInit, RefusesADuplicateMotorId) {
  auto config = OneBusConfig("vcan0");
  config.joints[5].motor_id = 1;
  EXPECT_TRUE(Mentions(InitError(config), "joints[5] (FL_calf_joint).motor_id = 1 is used twice on bus 0"));
}

TEST(CanHardwareInit, RefusesAMotorIdEqualToTheHostId) {
  auto config = OneBusConfig("vcan0");
  config.buses[0].host_id = 3;
  EXPECT_TRUE(Mentions(InitError(config), "joints[2] (FR_calf_joint).motor_id = 3 is buses[0].host_id"));
}

TEST(CanHardwareInit, RefusesABadDirection) {
  auto config = OneBusConfig("vcan0");
  config.joints[1].direction = 0;
  EXPECT_TRUE(Mentions(InitError(config), "joints[1] (FR_thigh_joint).direction = 0; allowed: 1 or -1"));
}

TEST(CanHardwareInit, RefusesAMissingMotorModel) {
  auto config = OneBusConfig("vcan0");
  config.joints[9].motor_model = 2;
  EXPECT_TRUE(Mentions(InitError(config), "joints[9] (RL_hip_joint).motor_model = 2; allowed: 0..0"));
}

TEST(CanHardwareInit, RefusesABadMotorModelRange) {
  auto config = OneBusConfig("vcan0");
  config.motor_models[0].v_max = -100.0;
  EXPECT_TRUE(Mentions(InitError(config), "motor_models[0] ('test_mit'): v_min = -65, v_max = -100 rad/s"));
}

TEST(CanHardwareInit, RefusesJointLimitsOutsideTheMotorRange) {
  auto config = OneBusConfig("vcan0");
  config.joints[0].upper = 20.0;
  EXPECT_TRUE(Mentions(InitError(config),
                       "joints[0] (FR_hip_joint): limits [-1, 20] rad are motor positions [-1, 20] rad, "
                       "outside motor_models[0] ('test_mit') p range [-12.5, 12.5] rad"));
}

TEST(CanHardwareInit, RefusesAConfigWithoutBuses) {
  auto config = OneBusConfig("vcan0");
  config.buses.clear();
  EXPECT_TRUE(Mentions(InitError(config), "buses: 0 buses; allowed: 1..8"));
}

TEST(CanHardwareInit, RefusesAnEmptyInterfaceName) {
  EXPECT_TRUE(Mentions(InitError(OneBusConfig("")), "buses[0].interface = '' (0 characters)"));
}

TEST(CanHardwareInit, RefusesTwoBusesOnOneInterface) {
  auto config = OneBusConfig("vcan0");
  config.buses.resize(2);
  config.buses[1].interface = "vcan0";
  config.joints[3].bus = 1;
  EXPECT_TRUE(Mentions(InitError(config), "buses[1].interface = 'vcan0' is also buses[0].interface"));
}

TEST(CanHardwareInit, RefusesImuIdsOverlappingTheHostId) {
  auto config = OneBusConfig("vcan0");
  config.imu.base_id = 0x7FF;
  EXPECT_TRUE(Mentions(InitError(config), "imu.base_id = 2047; allowed: 0..2045"));
}

TEST(CanHardwareInit, RefusesNonPositiveMaxMissedReplies) {
  auto config = OneBusConfig("vcan0");
  config.max_missed_replies = 0;
  EXPECT_TRUE(Mentions(InitError(config), "max_missed_replies = 0; allowed: 1..1000"));
}

TEST(CanHardwareInit, ListsEveryProblem) {
  auto config = OneBusConfig("vcan0");
  config.joints[0].direction = 2;
  config.joints[1].direction = 3;
  const std::string error = InitError(config);
  EXPECT_TRUE(Mentions(error, "direction = 2"));
  EXPECT_TRUE(Mentions(error, "direction = 3"));
}

TEST(CanHardwareLifecycle, ConfigureNeedsInit) {
  CanHardware hw(OneBusConfig("vcan0"));
  EXPECT_EQ(hw.Configure(), TransitionStatus::kError);
  EXPECT_TRUE(Mentions(hw.last_error(), "Configure: needs a successful Init"));
}

TEST(CanHardwareLifecycle, WriteBeforeActivateIsAnError) {
  CanHardware hw(OneBusConfig("vcan0"));
  ASSERT_EQ(hw.Init(), TransitionStatus::kOk);
  EXPECT_EQ(hw.Write(RobotCommand{}), CycleStatus::kError);
  RobotState state;
  EXPECT_EQ(hw.Read(&state), CycleStatus::kError);
}

TEST(CanHardwareLifecycle, ConfigureNamesTheFailedCallAndInterface) {
  // Fails at socket() where the kernel has no CAN and at SIOCGIFINDEX where it has.
  CanHardware hw(OneBusConfig("nosuchcan9"));
  ASSERT_EQ(hw.Init(), TransitionStatus::kOk);
  EXPECT_EQ(hw.Configure(), TransitionStatus::kError);
  EXPECT_TRUE(Mentions(hw.last_error(), "Configure: CAN bus 'nosuchcan9': "));
  EXPECT_TRUE(Mentions(hw.last_error(), " failed: "));
  EXPECT_EQ(hw.lifecycle(), Lifecycle::kUnconfigured);
}

}  // namespace
}  // namespace surefoot::hal::can
