#include "daemon/safety_supervisor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon {
namespace {

using hal::CycleStatus;
using hal::CommandMode;

constexpr double kDampingKd = 2.0;
constexpr int kThigh = 1;  // FR thigh: limits [-0.524, 3.927], 20 rad/s, 35.278 N m

class SafetySupervisorTest : public ::testing::Test {
 protected:
  SafetySupervisorTest() : robot_(testing::TestRobotConfig()), supervisor_(robot_, config_, kDampingKd) {}

  // A healthy measurement at the nominal stance; each call advances the stamp.
  hal::RobotState GoodState() {
    hal::RobotState state;
    state.stamp = std::chrono::milliseconds(4 * ++cycle_);
    for (std::size_t j = 0; j < state.joints.size(); ++j) {
      state.joints[j].position = robot_.nominal_stance[j];
      state.joints[j].velocity = 0.0;
      state.joints[j].torque = 1.0;
      state.joints[j].temperature = 30.0;
    }
    state.imu.valid = true;
    return state;
  }

  hal::RobotCommand PdCommand() const {
    hal::RobotCommand command;
    for (std::size_t j = 0; j < command.joints.size(); ++j) {
      command.joints[j] = {CommandMode::kPd, robot_.nominal_stance[j], 0.0, 80.0, 2.0, 0.0};
    }
    return command;
  }

  const SafetyStatus& Check(const hal::RobotState& state, CycleStatus read = CycleStatus::kOk,
                            CycleStatus write = CycleStatus::kOk, SafetyRequests requests = {}) {
    return supervisor_.Check(state, read, write, requests);
  }

  static bool IsDamping(const hal::RobotCommand& command) {
    for (const auto& joint : command.joints) {
      if (joint.mode != CommandMode::kDamping || joint.kd != kDampingKd || joint.kp != 0.0) {
        return false;
      }
    }
    return true;
  }

  config::RobotConfig robot_;
  SafetyConfig config_;  // timeout_cycles 3, margin 0.1 rad, factors 1.0 / 1.25
  SafetySupervisor supervisor_;
  int cycle_ = 0;
};

TEST_F(SafetySupervisorTest, CommandInsideTheLimitsPassesUnchanged) {
  EXPECT_FALSE(Check(GoodState()).damping);
  hal::RobotCommand command = PdCommand();
  const hal::RobotCommand original = command;
  const SafetyStatus& status = supervisor_.Filter(&command);
  EXPECT_FALSE(status.damping);
  EXPECT_EQ(status.clamped_joints, 0u);
  for (std::size_t j = 0; j < command.joints.size(); ++j) {
    EXPECT_EQ(command.joints[j].position, original.joints[j].position);
    EXPECT_EQ(command.joints[j].kp, original.joints[j].kp);
  }
}

TEST_F(SafetySupervisorTest, TorqueIsClampedToTheLimit) {
  Check(GoodState());
  hal::RobotCommand command = PdCommand();
  command.joints[kThigh] = {CommandMode::kTorque, 0.0, 0.0, 0.0, 0.0, -100.0};
  const SafetyStatus& status = supervisor_.Filter(&command);
  EXPECT_DOUBLE_EQ(command.joints[kThigh].torque, -35.278);
  EXPECT_EQ(status.clamped_joints, 1u << kThigh);
  EXPECT_FALSE(status.damping);
}

TEST_F(SafetySupervisorTest, PositionTargetIsClampedIntoTheLimits) {
  Check(GoodState());
  hal::RobotCommand command = PdCommand();
  command.joints[kThigh].position = 5.0;
  supervisor_.Filter(&command);
  EXPECT_DOUBLE_EQ(command.joints[kThigh].position, 3.927);
}

TEST_F(SafetySupervisorTest, VelocityTargetIsClampedToTheLimit) {
  Check(GoodState());
  hal::RobotCommand command = PdCommand();
  command.joints[kThigh].velocity = 50.0;
  supervisor_.Filter(&command);
  EXPECT_DOUBLE_EQ(command.joints[kThigh].velocity, 20.0);
}

TEST_F(SafetySupervisorTest, PositionBeyondTheLimitAndMarginLatchesDamping) {
  hal::RobotState state = GoodState();
  state.joints[kThigh].position = 3.927 + 0.15;
  const SafetyStatus& status = Check(state);
  EXPECT_TRUE(status.damping);
  EXPECT_EQ(status.reason, Fault::kPositionLimit);
  EXPECT_EQ(status.reason_joint, kThigh);
  hal::RobotCommand command = PdCommand();
  supervisor_.Filter(&command);
  EXPECT_TRUE(IsDamping(command));
}

TEST_F(SafetySupervisorTest, PositionWithinTheMarginIsTolerated) {
  hal::RobotState state = GoodState();
  state.joints[kThigh].position = 3.927 + 0.05;
  EXPECT_FALSE(Check(state).damping);
}

TEST_F(SafetySupervisorTest, SpeedBeyondTheVelocityLimitLatchesDamping) {
  hal::RobotState state = GoodState();
  state.joints[kThigh].velocity = -21.0;
  const SafetyStatus& status = Check(state);
  EXPECT_EQ(status.reason, Fault::kVelocityLimit);
  EXPECT_EQ(status.reason_joint, kThigh);
}

TEST_F(SafetySupervisorTest, TorqueBeyondTheFaultFactorLatchesDamping) {
  hal::RobotState state = GoodState();
  state.joints[kThigh].torque = 35.278 * 1.2;  // over the limit, under the factor 1.25
  EXPECT_FALSE(Check(state).damping);
  state = GoodState();
  state.joints[kThigh].torque = 35.278 * 1.3;
  EXPECT_EQ(Check(state).reason, Fault::kTorqueLimit);
}

TEST_F(SafetySupervisorTest, JointSilentForTimeoutCyclesLatchesDamping) {
  for (int cycle = 1; cycle <= config_.timeout_cycles; ++cycle) {
    hal::RobotState state = GoodState();
    state.joints[7] = hal::JointState{};
    state.joints[7].faults = hal::kNotReporting;
    const SafetyStatus& status = Check(state, CycleStatus::kDegraded);
    EXPECT_EQ(status.damping, cycle == config_.timeout_cycles) << "cycle " << cycle;
  }
  EXPECT_EQ(supervisor_.status().reason, Fault::kJointNotReporting);
  EXPECT_EQ(supervisor_.status().reason_joint, 7);
}

TEST_F(SafetySupervisorTest, JointThatReportsAgainBeforeTheTimeoutIsTolerated) {
  for (int cycle = 0; cycle < 10; ++cycle) {
    hal::RobotState state = GoodState();
    if (cycle % config_.timeout_cycles != 0) state.joints[2].velocity = hal::kNaN;
    EXPECT_FALSE(Check(state).damping) << "cycle " << cycle;
  }
}

TEST_F(SafetySupervisorTest, ReadErrorsForTimeoutCyclesLatchDamping) {
  Check(GoodState());
  for (int cycle = 1; cycle < config_.timeout_cycles; ++cycle) {
    EXPECT_FALSE(Check(hal::RobotState{}, CycleStatus::kError).damping);
  }
  EXPECT_EQ(Check(hal::RobotState{}, CycleStatus::kError).reason, Fault::kReadError);
}

TEST_F(SafetySupervisorTest, WriteErrorsForTimeoutCyclesLatchDamping) {
  for (int cycle = 1; cycle < config_.timeout_cycles; ++cycle) {
    EXPECT_FALSE(Check(GoodState(), CycleStatus::kOk, CycleStatus::kError).damping);
  }
  EXPECT_EQ(Check(GoodState(), CycleStatus::kOk, CycleStatus::kError).reason, Fault::kWriteError);
}

TEST_F(SafetySupervisorTest, StampThatStopsAdvancingLatchesStaleState) {
  const hal::RobotState state = GoodState();
  Check(state);
  for (int cycle = 1; cycle < config_.timeout_cycles; ++cycle) EXPECT_FALSE(Check(state).damping);
  EXPECT_EQ(Check(state).reason, Fault::kStaleState);
}

TEST_F(SafetySupervisorTest, InvalidImuForTimeoutCyclesLatchesDamping) {
  for (int cycle = 1; cycle <= config_.timeout_cycles; ++cycle) {
    hal::RobotState state = GoodState();
    state.imu.valid = false;
    Check(state);
  }
  EXPECT_EQ(supervisor_.status().reason, Fault::kImuTimeout);
}

TEST_F(SafetySupervisorTest, InvalidImuIsToleratedWhenNotRequired) {
  config_.require_imu = false;
  SafetySupervisor supervisor(robot_, config_, kDampingKd);
  for (int cycle = 0; cycle < 2 * config_.timeout_cycles; ++cycle) {
    hal::RobotState state = GoodState();
    state.imu.valid = false;
    EXPECT_FALSE(supervisor.Check(state, CycleStatus::kOk, CycleStatus::kOk, {}).damping);
  }
}

TEST_F(SafetySupervisorTest, MotorFaultLatchesDampingAtOnce) {
  hal::RobotState state = GoodState();
  state.joints[11].faults = hal::kOverTemperature;
  const SafetyStatus& status = Check(state);
  EXPECT_EQ(status.reason, Fault::kMotorFault);
  EXPECT_EQ(status.reason_joint, 11);
}

TEST_F(SafetySupervisorTest, EStopDampsInTheSameCycle) {
  const SafetyStatus& status = Check(GoodState(), CycleStatus::kOk, CycleStatus::kOk, {true, false});
  EXPECT_TRUE(status.damping);
  EXPECT_EQ(status.reason, Fault::kEStop);
  hal::RobotCommand command = PdCommand();
  command.stamp = std::chrono::milliseconds(12);
  supervisor_.Filter(&command);
  EXPECT_TRUE(IsDamping(command));
  EXPECT_EQ(command.stamp, std::chrono::milliseconds(12));
}

TEST_F(SafetySupervisorTest, FaultStaysLatchedAfterItsCauseIsGone) {
  Check(GoodState(), CycleStatus::kOk, CycleStatus::kOk, {true, false});
  for (int cycle = 0; cycle < 5; ++cycle) EXPECT_TRUE(Check(GoodState()).damping);
}

TEST_F(SafetySupervisorTest, ResetClearsALatchWhoseCauseIsGone) {
  Check(GoodState(), CycleStatus::kOk, CycleStatus::kOk, {true, false});
  const SafetyStatus& status = Check(GoodState(), CycleStatus::kOk, CycleStatus::kOk, {false, true});
  EXPECT_FALSE(status.damping);
  EXPECT_EQ(status.faults, 0u);
  EXPECT_EQ(status.reason, Fault::kNone);
}

TEST_F(SafetySupervisorTest, ResetWhileTheCausePersistsKeepsDamping) {
  hal::RobotState state = GoodState();
  state.joints[0].faults = hal::kEncoderFault;
  Check(state);
  state = GoodState();
  state.joints[0].faults = hal::kEncoderFault;
  const SafetyStatus& status = Check(state, CycleStatus::kOk, CycleStatus::kOk, {false, true});
  EXPECT_TRUE(status.damping);
  EXPECT_EQ(status.reason, Fault::kMotorFault);
}

TEST_F(SafetySupervisorTest, FirstFaultIsTheReasonAndLaterOnesAddFlags) {
  hal::RobotState state = GoodState();
  state.joints[3].velocity = 30.0;
  Check(state);
  state = GoodState();
  state.joints[5].faults = hal::kOverCurrent;
  const SafetyStatus& status = Check(state);
  EXPECT_EQ(status.reason, Fault::kVelocityLimit);
  EXPECT_EQ(status.reason_joint, 3);
  EXPECT_EQ(status.faults, FaultBit(Fault::kVelocityLimit) | FaultBit(Fault::kMotorFault));
  EXPECT_EQ(DescribeFaults(status.faults), "motor fault, velocity limit");
}

TEST_F(SafetySupervisorTest, NonFiniteCommandLatchesBadCommand) {
  Check(GoodState());
  hal::RobotCommand command = PdCommand();
  command.joints[4].torque = std::nan("");
  const SafetyStatus& status = supervisor_.Filter(&command);
  EXPECT_EQ(status.reason, Fault::kBadCommand);
  EXPECT_EQ(status.reason_joint, 4);
  EXPECT_TRUE(IsDamping(command));
}

TEST_F(SafetySupervisorTest, NegativeGainLatchesBadCommand) {
  Check(GoodState());
  hal::RobotCommand command = PdCommand();
  command.joints[9].kd = -1.0;
  EXPECT_EQ(supervisor_.Filter(&command).reason, Fault::kBadCommand);
}

TEST(SafetySupervisorConfigTest, ZeroTimeoutIsRefusedWithTheField) {
  SafetyConfig config;
  config.timeout_cycles = 0;
  try {
    SafetySupervisor supervisor(testing::TestRobotConfig(), config, kDampingKd);
    FAIL() << "accepted timeout_cycles = 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "daemon.safety.timeout_cycles = 0 is out of range: >= 1");
  }
}

TEST(SafetySupervisorConfigTest, InvertedJointLimitsAreRefusedWithTheJoint) {
  config::RobotConfig robot = testing::TestRobotConfig();
  robot.joints[5].lower = 0.5;
  robot.joints[5].upper = -0.5;
  try {
    SafetySupervisor supervisor(robot, SafetyConfig{}, kDampingKd);
    FAIL() << "accepted lower > upper";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "robot config: joints[5] (FL_calf_joint): lower = 0.5, upper = -0.5: need finite "
                 "limits with lower < upper (rad)");
  }
}

TEST(SafetySupervisorConfigTest, NonPositiveDampingGainIsRefused) {
  try {
    SafetySupervisor supervisor(testing::TestRobotConfig(), SafetyConfig{}, 0.0);
    FAIL() << "accepted damping_kd = 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "stand_up.damping_kd = 0 is out of range: > 0 N m s/rad");
  }
}

}  // namespace
}  // namespace surefoot::daemon
