// The motor-bus emulator without sockets (sim/can_emulator.h): its frame handling and its pacing.

#include "sim/can_emulator.h"

#include <gtest/gtest.h>

#include <chrono>

#include "hal/can/mit_protocol.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

namespace can = hal::can;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

// A machine three times too slow: each step costs 3 ms of wall time for 1 ms of physics.
TEST(WallClockPacerTest, TooSlowAMachineLagsTheSimulatedTimeInsteadOfJumpingIt) {
  WallClockPacer pacer(nanoseconds(0), milliseconds(100), milliseconds(20));
  const nanoseconds dt = milliseconds(1);
  nanoseconds sim{0};
  nanoseconds wall = milliseconds(100);
  for (int i = 0; i < 3000; ++i) {
    wall += milliseconds(3);
    if (pacer.StepDue(sim, dt, wall)) sim += dt;  // one step of dt, never more
  }
  // Every call was due: the physics ran as fast as it could, at a third of real time.
  EXPECT_EQ(sim, milliseconds(3000));
  // What it did not simulate, as of the last call (made at sim - dt): all but the backlog allowed.
  EXPECT_EQ(pacer.behind(), milliseconds(9000) - (sim - dt) - milliseconds(20));
}

TEST(WallClockPacerTest, AFastMachineFollowsTheWallClock) {
  WallClockPacer pacer(milliseconds(5), milliseconds(100), milliseconds(20));
  const nanoseconds dt = milliseconds(1);
  nanoseconds sim = milliseconds(5);
  for (nanoseconds wall = milliseconds(100); wall <= milliseconds(1100); wall += nanoseconds(250000)) {
    while (pacer.StepDue(sim, dt, wall)) sim += dt;
    ASSERT_LE(sim - milliseconds(5), wall - milliseconds(100));
    ASSERT_GT(sim - milliseconds(5) + dt, wall - milliseconds(100));
  }
  EXPECT_EQ(pacer.behind(), nanoseconds(0));
  EXPECT_EQ(pacer.Until(sim, dt, milliseconds(1100)), milliseconds(1));
}

class EmulatedMotorsTest : public ::testing::Test {
 protected:
  const config::RobotConfig& robot_ = testing::RobotConfig();
  EmulatedMotors motors_{robot_};
  hal::RobotState state_;
  hal::RobotCommand command_;
  can::CanFrame reply_;

  static constexpr int kJoint = 7;  // RR thigh
  const config::JointConfig& joint() const { return robot_.joints[kJoint]; }
  const config::MotorModel& model() const {
    return robot_.motor_models[static_cast<std::size_t>(joint().motor_model)];
  }
  std::size_t bus() const { return static_cast<std::size_t>(joint().bus); }
  std::uint32_t id() const { return static_cast<std::uint32_t>(joint().motor_id); }
};

TEST_F(EmulatedMotorsTest, AnEnabledMotorLatchesTheCommandAsTheJointsAndAnswersWithItsState) {
  ASSERT_EQ(motors_.Handle(bus(), can::EncodeSpecial(id(), can::SpecialCommand::kEnterMotorMode),
                           state_, &command_, &reply_),
            EmulatedMotors::Handled::kSpecial);
  const double n = model().gear_ratio;
  const double d = joint().direction;
  can::MotorCommand m;
  m.position = d * (0.9 - joint().zero_offset) * n;
  m.kp = 80.0 / (n * n);
  m.kd = 2.0 / (n * n);
  m.torque = d * 6.0 / n;
  state_.joints[kJoint].position = 0.5;
  state_.joints[kJoint].velocity = -1.5;
  ASSERT_EQ(motors_.Handle(bus(), can::EncodeCommand(id(), m, model()), state_, &command_, &reply_),
            EmulatedMotors::Handled::kCommand);
  const hal::JointCommand& c = command_.joints[kJoint];
  EXPECT_EQ(c.mode, hal::CommandMode::kPd);
  EXPECT_NEAR(c.position, 0.9, 0.01);
  EXPECT_NEAR(c.kp, 80.0, 0.5);
  EXPECT_NEAR(c.kd, 2.0, 0.05);
  EXPECT_NEAR(c.torque, 6.0, 0.1);
  const can::RawReply raw = can::DecodeReplyRaw(reply_, static_cast<std::uint32_t>(robot_.buses[bus()].host_id));
  ASSERT_EQ(raw.status, can::FrameStatus::kOk);
  EXPECT_EQ(raw.motor_id, id());
  const can::MotorReply values = can::ScaleReply(raw, model());
  EXPECT_NEAR(d * values.position / n + joint().zero_offset, 0.5, 0.01);
  EXPECT_NEAR(d * values.velocity / n, -1.5, 0.05);
}

TEST_F(EmulatedMotorsTest, AMotorOutsideMotorModeDampsAndIgnoresTheCommandsGains) {
  can::MotorCommand m;
  m.kp = 1.0;
  ASSERT_EQ(motors_.Handle(bus(), can::EncodeCommand(id(), m, model()), state_, &command_, &reply_),
            EmulatedMotors::Handled::kCommand);
  EXPECT_EQ(command_.joints[kJoint].mode, hal::CommandMode::kDamping);
  EXPECT_EQ(command_.joints[kJoint].kp, 0.0);
}

TEST_F(EmulatedMotorsTest, FramesToNoMotorOfTheBusAreIgnored) {
  can::MotorCommand m;
  EXPECT_EQ(motors_.Handle(bus(), can::EncodeCommand(0x7E, m, model()), state_, &command_, &reply_),
            EmulatedMotors::Handled::kIgnored);
  can::CanFrame extended = can::EncodeCommand(id(), m, model());
  extended.extended = true;
  EXPECT_EQ(motors_.Handle(bus(), extended, state_, &command_, &reply_),
            EmulatedMotors::Handled::kIgnored);
  EXPECT_EQ(motors_.Handle(99, can::EncodeCommand(id(), m, model()), state_, &command_, &reply_),
            EmulatedMotors::Handled::kIgnored);
}

}  // namespace
}  // namespace surefoot::sim
