// The hal::Hardware lifecycle rules, checked through SimHardware: Init validates, Read needs
// Configure, Write needs Activate, Activate latches the measured pose so nothing jumps, and
// Deactivate damps before it switches the motors off.

#include <gtest/gtest.h>

#include <cmath>

#include "model/algorithms.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::sim {
namespace {

using testing::FlatGroundRig;

hal::RobotCommand HoldCommand(const model::Vector12& q) {
  hal::RobotCommand command;
  for (int j = 0; j < 12; ++j) {
    command.joints[j] = hal::JointCommand{hal::CommandMode::kPd, q[j], 0.0, 100.0, 3.0, 0.0};
  }
  return command;
}

TEST(SimHardwareLifecycleTest, ReadBeforeConfigureIsAnError) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  hal::RobotState state;
  EXPECT_EQ(rig.hardware.Read(&state), hal::CycleStatus::kError);
  EXPECT_EQ(rig.hardware.last_error(), "Read: hardware is not configured");
  EXPECT_TRUE(std::isnan(state.joints[0].position));
}

TEST(SimHardwareLifecycleTest, ConfigureBeforeInitIsRefused) {
  FlatGroundRig rig;
  EXPECT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kError);
  EXPECT_EQ(rig.hardware.lifecycle(), hal::Lifecycle::kUnconfigured);
  EXPECT_EQ(rig.hardware.last_error(), "Configure: Init has not succeeded");
}

TEST(SimHardwareLifecycleTest, WriteBeforeActivateIsAnErrorAndChangesNothing) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  EXPECT_EQ(rig.hardware.Write(HoldCommand(model::NominalStanceJoints())),
            hal::CycleStatus::kError);
  EXPECT_EQ(rig.hardware.last_error(), "Write: hardware is not active");
  EXPECT_EQ(rig.hardware.latched_command().joints[0].mode, hal::CommandMode::kOff);
}

TEST(SimHardwareLifecycleTest, ActivateLatchesTheMeasuredPoseSoNothingJumps) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  rig.Run(0.05);
  ASSERT_EQ(rig.hardware.Activate(), hal::TransitionStatus::kOk);
  const model::Vector12 q = rig.robot.truth().q;
  const model::Vector12 qd = rig.robot.truth().qd;
  for (int j = 0; j < 12; ++j) {
    const hal::JointCommand& latched = rig.hardware.latched_command().joints[j];
    EXPECT_EQ(latched.mode, hal::CommandMode::kPd);
    EXPECT_NEAR(latched.position, q[j], 2e-3) << "joint " << j;  // encoder noise and quantum
    EXPECT_EQ(latched.velocity, 0.0);
    EXPECT_EQ(latched.torque, 0.0);
  }
  rig.world.Step();
  // The first torque is the damping of the motion there was, not a step towards some target.
  const double largest_rate = qd.cwiseAbs().maxCoeff();
  EXPECT_LT(rig.hardware.motor_torques().cwiseAbs().maxCoeff(), 2.0 * largest_rate + 0.05);
}

TEST(SimHardwareLifecycleTest, DeactivateDampsThenSwitchesOff) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Activate(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Write(HoldCommand(model::NominalStanceJoints())), hal::CycleStatus::kOk);
  rig.Run(0.5);
  ASSERT_EQ(rig.hardware.Deactivate(), hal::TransitionStatus::kOk);
  EXPECT_EQ(rig.hardware.lifecycle(), hal::Lifecycle::kInactive);
  rig.Run(0.1);  // the robot sinks; every motor brakes its joint: tau = -kd qd (default kd)
  const model::Vector12 qd = rig.robot.truth().qd;  // the rates the next step's motors see
  rig.world.Step();
  const model::Vector12& tau = rig.hardware.motor_torques();
  for (int j = 0; j < 12; ++j) EXPECT_DOUBLE_EQ(tau[j], -2.0 * qd[j]) << "joint " << j;
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 0.01);
  rig.Run(0.5);  // past the damping time
  EXPECT_EQ(rig.hardware.motor_torques().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(rig.hardware.Write(HoldCommand(model::NominalStanceJoints())),
            hal::CycleStatus::kError);
}

TEST(SimHardwareLifecycleTest, InitRefusesABadMotorConfigWithTheReason) {
  SimConfig config = DefaultSimConfig();
  config.motors[2].viscous_damping_nm_s = -1.0;
  FlatGroundRig rig(1, config);
  EXPECT_EQ(rig.hardware.Init(), hal::TransitionStatus::kError);
  EXPECT_EQ(rig.hardware.last_error(),
            "Init: motor FR_calf_joint: viscous_damping_nm_s = -1 is out of range (allowed >= 0)");
}

TEST(SimHardwareLifecycleTest, WriteRefusesANonFiniteCommand) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Activate(), hal::TransitionStatus::kOk);
  const double latched = rig.hardware.latched_command().joints[4].position;
  hal::RobotCommand command = HoldCommand(model::NominalStanceJoints());
  command.joints[4].torque = std::nan("");
  EXPECT_EQ(rig.hardware.Write(command), hal::CycleStatus::kError);
  EXPECT_EQ(rig.hardware.latched_command().joints[4].position, latched);
}

TEST(SimHardwareLifecycleTest, ReadIsStampedWithSimulatedTime) {
  FlatGroundRig rig;
  ASSERT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
  rig.Run(0.123);
  hal::RobotState state;
  EXPECT_EQ(rig.hardware.Read(&state), hal::CycleStatus::kOk);
  EXPECT_EQ(state.stamp, std::chrono::milliseconds(123));
  EXPECT_TRUE(state.imu.valid);
}

}  // namespace
}  // namespace surefoot::sim
