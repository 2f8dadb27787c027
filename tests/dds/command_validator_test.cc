#include "daemon/command_validator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;  // ns since the epoch
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CommandRequest Command(CommandKind kind, std::uint64_t sequence = 1, std::uint64_t session = 7) {
  CommandRequest command;
  command.session = session;
  command.sequence_number = sequence;
  command.stamp_ns = kNow - 1'000'000;  // 1 ms in flight
  command.kind = static_cast<int>(kind);
  return command;
}

RobotContext Robot(OperatorMode mode) {
  RobotContext robot;
  robot.now_ns = kNow;
  robot.mode = mode;
  return robot;
}

TEST(CommandValidatorTest, AcceptsStandWhenDamped) {
  CommandValidator validator;
  const Verdict verdict = validator.Validate(Command(CommandKind::kStand), Robot(OperatorMode::kDamped));
  EXPECT_TRUE(verdict.accepted) << verdict.text;
  EXPECT_EQ(verdict.reason, RefusalReason::kNone);
  EXPECT_EQ(verdict.command.kind, CommandKind::kStand);
  EXPECT_EQ(verdict.command.session, 7u);
  EXPECT_EQ(verdict.command.sequence_number, 1u);
  EXPECT_FALSE(verdict.command.internal);
}

TEST(CommandValidatorTest, NormalisesTheWalkDirection) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.direction_B = {0.3, 0.4};
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  ASSERT_TRUE(verdict.accepted) << verdict.text;
  EXPECT_DOUBLE_EQ(verdict.command.walk.direction_B[0], 0.6);
  EXPECT_DOUBLE_EQ(verdict.command.walk.direction_B[1], 0.8);
}

TEST(CommandValidatorTest, RefusesStaleStamp) {
  CommandValidator validator;  // max_age 0.5 s
  CommandRequest stand = Command(CommandKind::kStand);
  stand.stamp_ns = kNow - 2'500'000'000;
  const Verdict verdict = validator.Validate(stand, Robot(OperatorMode::kDamped));
  EXPECT_FALSE(verdict.accepted);
  EXPECT_EQ(verdict.reason, RefusalReason::kStale);
  EXPECT_THAT(verdict.text, HasSubstr("is 2.5 s old: more than max_age 0.5 s"));
}

TEST(CommandValidatorTest, HonoursConfiguredMaxAge) {
  CommandLimits limits;
  limits.max_age = std::chrono::seconds(5);
  CommandValidator validator(limits);
  CommandRequest stand = Command(CommandKind::kStand);
  stand.stamp_ns = kNow - 2'500'000'000;
  EXPECT_TRUE(validator.Validate(stand, Robot(OperatorMode::kDamped)).accepted);
}

TEST(CommandValidatorTest, RefusesStampAheadOfTheClock) {
  CommandValidator validator;  // max_future 0.1 s
  CommandRequest stand = Command(CommandKind::kStand);
  stand.stamp_ns = kNow + 300'000'000;
  const Verdict verdict = validator.Validate(stand, Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kFuture);
  EXPECT_THAT(verdict.text, HasSubstr("0.3 s ahead of the daemon's clock: more than max_future 0.1 s"));
}

TEST(CommandValidatorTest, RefusesReplayedSequenceNumber) {
  CommandValidator validator;
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 5), Robot(OperatorMode::kDamped)).accepted);
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kStand, 5), Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kReplayed);
  EXPECT_THAT(verdict.text, HasSubstr("sequence_number = 5 does not increase in session 0x7: "
                                      "the last one was 5"));
}

TEST(CommandValidatorTest, RefusesOlderSequenceNumber) {
  CommandValidator validator;
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 5), Robot(OperatorMode::kDamped)).accepted);
  EXPECT_EQ(validator.Validate(Command(CommandKind::kStand, 4), Robot(OperatorMode::kDamped)).reason,
            RefusalReason::kReplayed);
}

TEST(CommandValidatorTest, SequenceNumbersAreCountedPerSession) {
  CommandValidator validator;
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 5, 1), Robot(OperatorMode::kDamped)).accepted);
  EXPECT_TRUE(validator.Validate(Command(CommandKind::kStand, 1, 2), Robot(OperatorMode::kDamped)).accepted);
}

TEST(CommandValidatorTest, RefusedCommandUsesUpItsSequenceNumber) {
  CommandValidator validator;
  // Refused (walk while damped), yet its number may not come again.
  ASSERT_EQ(validator.Validate(Command(CommandKind::kWalk, 3), Robot(OperatorMode::kDamped)).reason,
            RefusalReason::kIllegalTransition);
  EXPECT_EQ(validator.Validate(Command(CommandKind::kStand, 3), Robot(OperatorMode::kDamped)).reason,
            RefusalReason::kReplayed);
}

TEST(CommandValidatorTest, RefusesSequenceNumberZero) {
  CommandValidator validator;
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kStand, 0), Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "sequence_number = 0 is out of range: >= 1");
}

TEST(CommandValidatorTest, RefusesNewSessionWhenTableHoldsOnlyRecentSessions) {
  CommandLimits limits;
  limits.max_sessions = 2;
  CommandValidator validator(limits);
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 1, 1), Robot(OperatorMode::kDamped)).accepted);
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 1, 2), Robot(OperatorMode::kDamped)).accepted);
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kStand, 1, 3), Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kTooManySessions);
  EXPECT_THAT(verdict.text, HasSubstr("all max_sessions = 2 sessions were active"));
}

TEST(CommandValidatorTest, ReusesTheEntryOfAQuietSession) {
  CommandLimits limits;
  limits.max_sessions = 1;
  CommandValidator validator(limits);
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 1, 1), Robot(OperatorMode::kDamped)).accepted);
  RobotContext later = Robot(OperatorMode::kDamped);
  later.now_ns += 700'000'000;  // > max_age + max_future after session 1's last command
  CommandRequest other = Command(CommandKind::kStand, 1, 2);
  other.stamp_ns = later.now_ns;
  EXPECT_TRUE(validator.Validate(other, later).accepted);
}

TEST(CommandValidatorTest, RefusesUnknownKind) {
  CommandValidator validator;
  CommandRequest command = Command(CommandKind::kStand);
  command.kind = 9;
  const Verdict verdict = validator.Validate(command, Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kUnknownKind);
  EXPECT_THAT(verdict.text, HasSubstr("kind = 9 is not a command: 0 to 6"));
}

TEST(CommandValidatorTest, RefusesNaNSpeed) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.speed = kNaN;
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kNotFinite);
  EXPECT_EQ(verdict.text, "walk.speed = nan is not a finite number");
}

TEST(CommandValidatorTest, RefusesInfiniteDirection) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.direction_B[1] = -std::numeric_limits<double>::infinity();
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kNotFinite);
  EXPECT_EQ(verdict.text, "walk.direction_B[1] = -inf is not a finite number");
}

TEST(CommandValidatorTest, RefusesNaNTargetEvenWhenWalkingInADirection) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.target_W[0] = kNaN;
  EXPECT_EQ(validator.Validate(walk, Robot(OperatorMode::kStanding)).reason,
            RefusalReason::kNotFinite);
}

TEST(CommandValidatorTest, RefusesSpeedAboveMaximum) {
  CommandValidator validator;  // max_speed 0.1 m/s
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.speed = 0.5;
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "walk.speed = 0.5 m/s is out of range: (0, 0.1] m/s");
}

TEST(CommandValidatorTest, RefusesZeroSpeed) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.speed = 0.0;
  EXPECT_EQ(validator.Validate(walk, Robot(OperatorMode::kStanding)).reason,
            RefusalReason::kOutOfRange);
}

TEST(CommandValidatorTest, RefusesYawRateBeyondMaximum) {
  CommandValidator validator;  // max_yaw_rate 0.3 rad/s
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.yaw_rate = -0.4;
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "walk.yaw_rate = -0.4 rad/s is out of range: [-0.3, 0.3] rad/s");
}

TEST(CommandValidatorTest, RefusesDirectionComponentBeyondOne) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.direction_B = {2.0, 0.0};
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "walk.direction_B[0] = 2 is out of range: [-1, 1]");
}

TEST(CommandValidatorTest, RefusesZeroDirection) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.direction_B = {0.0, 0.05};
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "walk.direction_B = (0, 0.05) is out of range: its norm 0.05 is below 0.1");
}

TEST(CommandValidatorTest, RefusesTargetTooFarFromTheRobot) {
  CommandValidator validator;  // max_target_distance 10 m
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.goal = GoalKind::kTarget;
  walk.walk.target_W = {13.0, 4.0};
  RobotContext robot = Robot(OperatorMode::kStanding);
  robot.p_WB = {1.0, -1.0};  // 13 m away
  const Verdict verdict = validator.Validate(walk, robot);
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text, "walk.target_W = (13, 4) m is out of range: 13 m from the robot, more than 10 m");
}

TEST(CommandValidatorTest, AcceptsTargetNearTheRobot) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.goal = GoalKind::kTarget;
  walk.walk.target_W = {12.0, -1.0};
  RobotContext robot = Robot(OperatorMode::kStanding);
  robot.p_WB = {4.0, -1.0};
  EXPECT_TRUE(validator.Validate(walk, robot).accepted);
}

TEST(CommandValidatorTest, RefusesUnknownGoal) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.goal = static_cast<GoalKind>(5);
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_THAT(verdict.text, HasSubstr("walk.goal = 5"));
}

TEST(CommandValidatorTest, IgnoresWalkFieldsOfOtherCommands) {
  CommandValidator validator;
  CommandRequest stand = Command(CommandKind::kStand);
  stand.walk.speed = kNaN;
  const Verdict verdict = validator.Validate(stand, Robot(OperatorMode::kDamped));
  EXPECT_TRUE(verdict.accepted) << verdict.text;
  EXPECT_DOUBLE_EQ(verdict.command.walk.speed, WalkRequest{}.speed);
}

TEST(CommandValidatorTest, RefusesWalkWhenDamped) {
  CommandValidator validator;
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kWalk), Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kIllegalTransition);
  EXPECT_EQ(verdict.text, "walk is not allowed in mode DAMPED: allowed in STANDING, WALKING");
}

TEST(CommandValidatorTest, RefusesDampWhileWalking) {
  CommandValidator validator;
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kDamp), Robot(OperatorMode::kWalking));
  EXPECT_EQ(verdict.reason, RefusalReason::kIllegalTransition);
  EXPECT_EQ(verdict.text,
            "damp is not allowed in mode WALKING: allowed in DAMPED, STANDING_UP, STANDING, "
            "SITTING_DOWN");
}

TEST(CommandValidatorTest, RefusesResetWithoutFault) {
  CommandValidator validator;
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kReset), Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kIllegalTransition);
  EXPECT_EQ(verdict.text, "reset is not allowed in mode STANDING: allowed in FAULT");
}

TEST(CommandValidatorTest, RefusesStandWhileFaultLatched) {
  CommandValidator validator;
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kStand), Robot(OperatorMode::kFault));
  EXPECT_EQ(verdict.reason, RefusalReason::kFaultLatched);
  EXPECT_EQ(verdict.text,
            "stand is not allowed while a fault is latched (mode FAULT): estop and reset only");
}

CommandLimits WithoutLocomotion() {
  CommandLimits limits;
  limits.locomotion = false;
  return limits;
}

TEST(CommandValidatorTest, RefusesWalkWithoutLocomotion) {
  CommandValidator validator(WithoutLocomotion());
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kWalk), Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kUnavailable);
  EXPECT_EQ(verdict.text,
            "walking is not available in this build: no locomotion controller (walk refused)");
}

TEST(CommandValidatorTest, RefusesReturnSafeWithoutLocomotion) {
  CommandValidator validator(WithoutLocomotion());
  const Verdict verdict =
      validator.Validate(Command(CommandKind::kReturnSafe), Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kUnavailable);
}

TEST(CommandValidatorTest, ChecksAWalksNumbersBeforeLocomotion) {
  CommandValidator validator(WithoutLocomotion());
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.speed = kNaN;
  EXPECT_EQ(validator.Validate(walk, Robot(OperatorMode::kStanding)).reason,
            RefusalReason::kNotFinite);
}

TEST(CommandValidatorTest, AcceptsStopWithoutLocomotion) {
  CommandValidator validator(WithoutLocomotion());
  EXPECT_TRUE(
      validator.Validate(Command(CommandKind::kStop), Robot(OperatorMode::kStanding)).accepted);
}

TEST(CommandValidatorTest, AcceptsResetWhileFaultLatched) {
  CommandValidator validator;
  EXPECT_TRUE(validator.Validate(Command(CommandKind::kReset), Robot(OperatorMode::kFault)).accepted);
}

TEST(CommandValidatorTest, AcceptsEStopInEveryMode) {
  CommandValidator validator;
  for (int m = 0; m < kNumOperatorModes; ++m) {
    const auto mode = static_cast<OperatorMode>(m);
    const Verdict verdict = validator.Validate(
        Command(CommandKind::kEStop, static_cast<std::uint64_t>(m) + 1), Robot(mode));
    EXPECT_TRUE(verdict.accepted) << ToString(mode) << ": " << verdict.text;
  }
}

TEST(CommandValidatorTest, ModeTableMatchesTheDocumentedStateMachine) {
  // Rows: damp, stand, walk, stop, return-safe, estop, reset. Columns: DAMPED, STANDING_UP,
  // STANDING, WALKING, STOPPING, RETURNING_SAFE, SITTING_DOWN, FAULT.
  const char* expected[kNumCommandKinds] = {
      "11100010", "11100010", "00110000", "00111100", "00011000", "11111111", "00000001"};
  for (int k = 0; k < kNumCommandKinds; ++k) {
    std::string row;
    for (int m = 0; m < kNumOperatorModes; ++m) {
      row += IsAllowed(static_cast<CommandKind>(k), static_cast<OperatorMode>(m)) ? '1' : '0';
    }
    EXPECT_EQ(row, expected[k]) << ToString(static_cast<CommandKind>(k));
  }
}

TEST(CommandValidatorTest, StaleCheckComesBeforeTheSequenceNumber) {
  CommandValidator validator;
  ASSERT_TRUE(validator.Validate(Command(CommandKind::kStand, 5), Robot(OperatorMode::kDamped)).accepted);
  CommandRequest replay = Command(CommandKind::kStand, 5);
  replay.stamp_ns = kNow - 3'000'000'000;
  EXPECT_EQ(validator.Validate(replay, Robot(OperatorMode::kDamped)).reason, RefusalReason::kStale);
}

TEST(CommandLimitsTest, RefusesNonPositiveMaxAge) {
  CommandLimits limits;
  limits.max_age = std::chrono::nanoseconds(0);
  try {
    ValidateCommandLimits(limits);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "dds.limits.max_age = 0 s is out of range: (0, 60] s");
  }
}

TEST(CommandLimitsTest, RefusesTooManySessions) {
  CommandLimits limits;
  limits.max_sessions = 5000;
  EXPECT_THROW(CommandValidator{limits}, std::invalid_argument);
}

// ---- sessions are bound to their writer, and a writer holds a share of the table ----

TEST(CommandValidatorTest, RefusesASessionUsedByAnotherWriter) {
  CommandValidator validator;
  CommandRequest first = Command(CommandKind::kStand, 1, 9);
  first.writer = 101;
  ASSERT_TRUE(validator.Validate(first, Robot(OperatorMode::kDamped)).accepted);
  CommandRequest hijack = Command(CommandKind::kDamp, 2, 9);
  hijack.writer = 202;  // another client reusing the session it saw in telemetry
  const Verdict verdict = validator.Validate(hijack, Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kReplayed);
  EXPECT_THAT(verdict.text, HasSubstr("belongs to another DDS writer"));
}

TEST(CommandValidatorTest, OneWriterCannotFillTheSessionTable) {
  CommandLimits limits;
  limits.max_sessions = 8;
  limits.max_sessions_per_writer = 2;
  CommandValidator validator(limits);
  for (std::uint64_t session = 1; session <= 2; ++session) {
    CommandRequest command = Command(CommandKind::kStand, 1, session);
    command.writer = 5;
    ASSERT_TRUE(validator.Validate(command, Robot(OperatorMode::kDamped)).accepted);
  }
  CommandRequest third = Command(CommandKind::kStand, 1, 3);
  third.writer = 5;
  const Verdict verdict = validator.Validate(third, Robot(OperatorMode::kDamped));
  EXPECT_EQ(verdict.reason, RefusalReason::kTooManySessions);
  EXPECT_THAT(verdict.text, HasSubstr("max_sessions_per_writer = 2"));
  CommandRequest operator_command = Command(CommandKind::kStand, 1, 4);
  operator_command.writer = 6;
  EXPECT_TRUE(validator.Validate(operator_command, Robot(OperatorMode::kDamped)).accepted);
}

// ---- every field used or refused ----

TEST(CommandValidatorTest, RefusesATargetWithoutAPositionEstimate) {
  CommandValidator validator;
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.goal = GoalKind::kTarget;
  walk.walk.target_W = {1e300, 0.0};
  RobotContext robot = Robot(OperatorMode::kStanding);
  robot.p_WB = {kNaN, kNaN};  // no estimate
  const Verdict verdict = validator.Validate(walk, robot);
  EXPECT_FALSE(verdict.accepted);
  EXPECT_EQ(verdict.reason, RefusalReason::kUnavailable);
  EXPECT_THAT(verdict.text, HasSubstr("walk.target_W needs the base position estimate"));
}

TEST(CommandValidatorTest, RefusesASpeedBelowTheMinimumWithTheRangeAndWhy) {
  CommandLimits limits;
  limits.min_speed = 0.025;
  limits.max_speed = 0.025;
  limits.speed_note = " (the crawl's pace)";
  CommandValidator validator(limits);
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.speed = 0.001;
  const Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text,
            "walk.speed = 0.001 m/s is out of range: [0.025, 0.025] m/s (the crawl's pace)");
  walk = Command(CommandKind::kWalk, 2);
  walk.walk.speed = 0.025;
  EXPECT_TRUE(validator.Validate(walk, Robot(OperatorMode::kStanding)).accepted);
}

// A probing walk cannot choose its speed: any other than probing_speed is refused, with why; the
// same speed in a walk without probing is in range.
TEST(CommandValidatorTest, AProbingWalkTakesOnlyTheProbingSpeed) {
  CommandLimits limits;
  limits.max_speed = 0.025;
  limits.probing_speed = 0.025;
  limits.probing_speed_note = " (it paces itself)";
  CommandValidator validator(limits);
  CommandRequest walk = Command(CommandKind::kWalk);
  walk.walk.probe = true;
  walk.walk.speed = 0.01;
  Verdict verdict = validator.Validate(walk, Robot(OperatorMode::kStanding));
  EXPECT_EQ(verdict.reason, RefusalReason::kOutOfRange);
  EXPECT_EQ(verdict.text,
            "walk.speed = 0.01 m/s is out of range for a probing walk: [0.025, 0.025] m/s (it "
            "paces itself)");
  walk = Command(CommandKind::kWalk, 2);
  walk.walk.probe = false;
  walk.walk.speed = 0.01;
  EXPECT_TRUE(validator.Validate(walk, Robot(OperatorMode::kStanding)).accepted);
  walk = Command(CommandKind::kWalk, 3);
  walk.walk.probe = true;
  walk.walk.speed = 0.025;
  EXPECT_TRUE(validator.Validate(walk, Robot(OperatorMode::kStanding)).accepted);
  limits.probing_speed = 0.05;  // beyond max_speed
  try {
    CommandValidator bad(limits);
    FAIL() << "accepted probing_speed 0.05 above max_speed 0.025";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dds.limits.probing_speed = 0.05 m/s is out of range: [0, 0.025] m/s");
  }
}

}  // namespace
}  // namespace surefoot::daemon
