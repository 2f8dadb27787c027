// The Sequencer's mapping of operator commands to the rt loop's requests, walking in particular:
// a walk in a direction, a stop, a walk to a target (aimed from the estimate, re-aimed as the
// bearing turns, stopped on arrival), and the operator mode of a walking rt loop.

#include "daemon/sequencer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace surefoot::daemon {
namespace {

// A walking (or other) rt loop state with a valid estimate at (x, y) and heading `yaw`.
DaemonState StateAt(ControlMode mode, double x, double y, double yaw, std::uint64_t applied) {
  DaemonState state;
  state.mode = mode;
  state.applied_intent = applied;
  state.estimate.valid = true;
  state.estimate.p_WB = {x, y, 0.4};
  state.estimate.quaternion_WB = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
  return state;
}

class SequencerTest : public ::testing::Test {
 protected:
  SequencerTest() : sequencer_(false, &commands_) {}

  // Hands `command` to the sequencer and runs one supervisor step on `state`.
  void Send(const ValidatedCommand& command, const DaemonState& state) {
    ValidatedCommand numbered = command;
    numbered.id = ++ids_;
    commands_.Push(numbered);
    sequencer_.Step(state, &intent_);
  }

  static ValidatedCommand Walk(double dx, double dy) {
    ValidatedCommand command;
    command.kind = CommandKind::kWalk;
    command.walk.probe = false;
    command.walk.direction_B = {dx, dy};
    return command;
  }

  static ValidatedCommand WalkTo(double x, double y) {
    ValidatedCommand command = Walk(1.0, 0.0);
    command.walk.goal = GoalKind::kTarget;
    command.walk.target_W = {x, y};
    return command;
  }

  CommandQueue commands_;
  Sequencer sequencer_;
  OperatorIntent intent_;
  std::uint64_t ids_ = 0;
};

TEST_F(SequencerTest, WalkAsksTheRtLoopToWalkInTheCommandsDirection) {
  Send(Walk(0.0, 1.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  EXPECT_EQ(intent_.request, Request::kWalk);
  EXPECT_EQ(intent_.sequence, 1u);
  EXPECT_DOUBLE_EQ(intent_.walk_direction_B[0], 0.0);
  EXPECT_DOUBLE_EQ(intent_.walk_direction_B[1], 1.0);
}

TEST_F(SequencerTest, StopWhileWalkingAsksForTheStand) {
  Send(Walk(1.0, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  ValidatedCommand stop;
  stop.kind = CommandKind::kStop;
  Send(stop, StateAt(ControlMode::kWalking, 0, 0, 0, 1));
  EXPECT_EQ(intent_.request, Request::kStand);
  EXPECT_EQ(intent_.sequence, 2u);
}

TEST_F(SequencerTest, WalkToATargetAimsAtItInTheBaseHeadingFrame) {
  // Heading 90 degrees (facing +y): a target straight up the y axis is straight ahead.
  Send(WalkTo(0.0, 1.0), StateAt(ControlMode::kBalancing, 0, 0, M_PI / 2, 0));
  EXPECT_EQ(intent_.request, Request::kWalk);
  EXPECT_NEAR(intent_.walk_direction_B[0], 1.0, 1e-12);
  EXPECT_NEAR(intent_.walk_direction_B[1], 0.0, 1e-12);
}

TEST_F(SequencerTest, WalkToATargetStopsOnArrival) {
  Send(WalkTo(1.0, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  ASSERT_EQ(intent_.request, Request::kWalk);
  sequencer_.Step(StateAt(ControlMode::kWalking, 0.5, 0.0, 0.0, 1), &intent_);
  EXPECT_EQ(intent_.sequence, 1u) << "still on the way: no new request";
  sequencer_.Step(StateAt(ControlMode::kWalking, 0.97, 0.01, 0.0, 1), &intent_);
  EXPECT_EQ(intent_.request, Request::kStand) << "within 5 cm: stop";
  EXPECT_EQ(intent_.sequence, 2u);
  sequencer_.Step(StateAt(ControlMode::kWalking, 0.98, 0.01, 0.0, 2), &intent_);
  EXPECT_EQ(intent_.sequence, 2u) << "the stop is asked for once";
}

TEST_F(SequencerTest, WalkToATargetReAimsWhenTheBearingTurns) {
  Send(WalkTo(1.0, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  // Drifted 0.3 m to the left of the line at x = 0.5: the target is now 31 degrees to the right.
  sequencer_.Step(StateAt(ControlMode::kWalking, 0.5, 0.3, 0.0, 1), &intent_);
  EXPECT_EQ(intent_.request, Request::kWalk);
  EXPECT_EQ(intent_.sequence, 2u);
  const double expected = std::atan2(-0.3, 0.5);
  EXPECT_NEAR(std::atan2(intent_.walk_direction_B[1], intent_.walk_direction_B[0]), expected, 1e-9);
  // On the new line the bearing turns by about a degree: no re-aim.
  sequencer_.Step(StateAt(ControlMode::kWalking, 0.6, 0.25, 0.0, 2), &intent_);
  EXPECT_EQ(intent_.sequence, 2u);
}

TEST_F(SequencerTest, WalkToATargetEndsWhenTheWalkEndsOtherwise) {
  Send(WalkTo(1.0, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  sequencer_.Step(StateAt(ControlMode::kBalancing, 0.5, 0.3, 0.0, 1), &intent_);  // a fallback
  sequencer_.Step(StateAt(ControlMode::kBalancing, 0.99, 0.0, 0.0, 1), &intent_);
  EXPECT_EQ(intent_.sequence, 1u) << "no re-aim or stop for a walk that has ended";
}

TEST_F(SequencerTest, WalkToWhereTheRobotStandsIsAStand) {
  Send(WalkTo(0.02, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  EXPECT_EQ(intent_.request, Request::kStand);
}

// ---- in order, one at a time, and the outcome of each ----

TEST_F(SequencerTest, ACommandWaitsUntilTheRtLoopTookThePreviousOne) {
  ValidatedCommand stand;
  stand.kind = CommandKind::kStand;
  ValidatedCommand damp;
  damp.kind = CommandKind::kDamp;
  stand.id = 1;
  damp.id = 2;
  ASSERT_TRUE(commands_.Push(stand));
  ASSERT_TRUE(commands_.Push(damp));
  sequencer_.Step(StateAt(ControlMode::kDamping, 0, 0, 0, 0), &intent_);
  EXPECT_EQ(intent_.request, Request::kStand);
  EXPECT_EQ(intent_.sequence, 1u);
  sequencer_.Step(StateAt(ControlMode::kDamping, 0, 0, 0, 0), &intent_);
  EXPECT_EQ(intent_.sequence, 1u) << "the damp went out before the rt loop took the stand";
  EXPECT_EQ(sequencer_.applied_command_id(), 0u);
  sequencer_.Step(StateAt(ControlMode::kStandingUp, 0, 0, 0, 1), &intent_);
  EXPECT_EQ(sequencer_.applied_command_id(), 1u);
  EXPECT_EQ(intent_.request, Request::kSitDown);
  EXPECT_EQ(intent_.sequence, 2u);
}

TEST_F(SequencerTest, AWalkCarriesProbingMapAndSpeedToTheRtLoop) {
  ValidatedCommand walk = Walk(1.0, 0.0);
  walk.walk.probe = true;
  walk.walk.use_map = true;
  walk.walk.speed = 0.02;
  Send(walk, StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  EXPECT_EQ(intent_.request, Request::kWalk);
  EXPECT_TRUE(intent_.walk_probe);
  EXPECT_TRUE(intent_.walk_use_map);
  EXPECT_DOUBLE_EQ(intent_.walk_speed, 0.02);
}

TEST_F(SequencerTest, ReturnSafeAsksTheRtLoopToReturnSafe) {
  ValidatedCommand command;
  command.kind = CommandKind::kReturnSafe;
  Send(command, StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  EXPECT_EQ(intent_.request, Request::kReturnSafe);
}

TEST_F(SequencerTest, ACommandValidatedBeforeADirectStopIsSuperseded) {
  DaemonState state = StateAt(ControlMode::kWalking, 0, 0, 0, 0);
  state.stops_taken = 1;  // the walking operator's stop took effect
  ValidatedCommand walk = Walk(0.0, 1.0);
  walk.stops_seen = 0;
  Send(walk, state);
  EXPECT_EQ(intent_.sequence, 0u) << "applied a walk the stop superseded";
  EXPECT_EQ(sequencer_.superseded_command_id(), 1u);
  EXPECT_EQ(sequencer_.applied_command_id(), 0u);
}

TEST_F(SequencerTest, AnIntentTheRtLoopSupersededIsReportedSuperseded) {
  Send(Walk(1.0, 0.0), StateAt(ControlMode::kBalancing, 0, 0, 0, 0));
  DaemonState state = StateAt(ControlMode::kBalancing, 0, 0, 0, 1);
  state.superseded_intent = 1;
  sequencer_.Step(state, &intent_);
  EXPECT_EQ(sequencer_.superseded_command_id(), 1u);
  EXPECT_EQ(sequencer_.applied_command_id(), 0u);
}

TEST(OperatorModeOfTest, WalkingAndStoppingAreTheOperatorsWalkingAndStopping) {
  DaemonState state;
  state.mode = ControlMode::kWalking;
  EXPECT_EQ(OperatorModeOf(state), OperatorMode::kWalking);
  state.walk.stopping = true;
  EXPECT_EQ(OperatorModeOf(state), OperatorMode::kStopping);
  state.safety.damping = true;
  EXPECT_EQ(OperatorModeOf(state), OperatorMode::kFault);
}

}  // namespace
}  // namespace surefoot::daemon
