#include "daemon/rt_cycle.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "daemon/stand_up_controller.h"
#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

class RtCycleTest : public ::testing::Test {
 protected:
  RtCycleTest()
      : robot_(testing::TestRobotConfig()),
        hardware_(testing::LyingPose()),
        cycle_(robot_, testing::TestControllerConfig(), testing::TestDaemonConfig()) {
    hardware_.Init();
    hardware_.Configure();
    hardware_.Activate();
  }

  void Ask(Request request) {
    ++intent_.sequence;
    intent_.request = request;
  }
  void Reset() { ++intent_.resets; }

  const DaemonState& Run(nanoseconds duration) {
    for (nanoseconds t{0}; t < duration; t += milliseconds(4)) {
      now_ += milliseconds(4);
      RunHalCycle(hardware_, &measured_, cycle_, now_, intent_, estops_, LoopTiming{});
    }
    return cycle_.state();
  }

  double MaxErrorTo(const JointArray& pose) const {
    double error = 0.0;
    for (int j = 0; j < hal::kNumJoints; ++j) {
      error = std::max(error, std::abs(hardware_.position(j) - pose[static_cast<std::size_t>(j)]));
    }
    return error;
  }

  config::RobotConfig robot_;
  testing::FakeHardware hardware_;
  RtCycle cycle_;
  hal::RobotState measured_;
  OperatorIntent intent_;
  std::uint64_t estops_ = 0;
  nanoseconds now_{0};
};

TEST_F(RtCycleTest, StaysDampingUntilAsked) {
  const DaemonState& state = Run(milliseconds(200));
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_EQ(hardware_.last_command().joints[0].mode, hal::CommandMode::kDamping);
  EXPECT_EQ(state.cycle, 50u);
}

TEST_F(RtCycleTest, StandRequestReachesTheNominalStanceAndHolds) {
  Ask(Request::kStand);
  EXPECT_EQ(Run(milliseconds(200)).mode, ControlMode::kStandingUp);
  const DaemonState& state = Run(milliseconds(800));
  EXPECT_EQ(state.mode, ControlMode::kStanding);
  EXPECT_LT(MaxErrorTo(robot_.nominal_stance), 0.01);
  EXPECT_EQ(state.command.joints[1].mode, hal::CommandMode::kPd);
  EXPECT_DOUBLE_EQ(state.command.joints[1].position, robot_.nominal_stance[1]);
  EXPECT_EQ(state.command.stamp, now_);
}

TEST_F(RtCycleTest, SitDownFromStandingEndsInDampingAtTheSitPose) {
  Ask(Request::kStand);
  Run(milliseconds(600));
  Ask(Request::kSitDown);
  EXPECT_EQ(Run(milliseconds(100)).mode, ControlMode::kSittingDown);
  const DaemonState& state = Run(milliseconds(400));
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_EQ(state.applied_intent, 2u);
  EXPECT_LT(MaxErrorTo(testing::TestDaemonConfig().sit_pose), 0.05);
}

TEST_F(RtCycleTest, SitDownWhileDampingStaysDamping) {
  Ask(Request::kSitDown);
  const DaemonState& state = Run(milliseconds(20));
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_EQ(state.applied_intent, 1u);
}

TEST_F(RtCycleTest, EStopDampsInTheCycleItArrives) {
  Ask(Request::kStand);
  Run(milliseconds(600));
  ++estops_;
  const DaemonState& state = Run(milliseconds(4));
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_EQ(state.safety.reason, Fault::kEStop);
  EXPECT_EQ(hardware_.last_command().joints[5].mode, hal::CommandMode::kDamping);
}

TEST_F(RtCycleTest, RequestsDuringAFaultAreDroppedAndAResetThenStandWorks) {
  ++estops_;
  Run(milliseconds(8));
  Ask(Request::kStand);
  EXPECT_EQ(Run(milliseconds(100)).mode, ControlMode::kDamping);  // dropped, not deferred
  Reset();
  EXPECT_EQ(Run(milliseconds(100)).mode, ControlMode::kDamping);  // reset alone does not stand
  Reset();
  Ask(Request::kStand);
  const DaemonState& state = Run(milliseconds(8));
  EXPECT_FALSE(state.safety.damping);
  EXPECT_EQ(state.mode, ControlMode::kStandingUp);
}

TEST_F(RtCycleTest, SilentJointWhileStandingPutsTheRobotInDamping) {
  Ask(Request::kStand);
  Run(milliseconds(600));
  hardware_.SetSilentJoints(1u << 4);
  const DaemonState& state = Run(milliseconds(12));  // timeout_cycles = 3
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_EQ(state.safety.reason, Fault::kJointNotReporting);
  EXPECT_EQ(state.safety.reason_joint, 4);
}

TEST_F(RtCycleTest, StandRequestWithAJointNotReportingDoesNotStart) {
  hardware_.SetSilentJoints(1u << 0);
  Ask(Request::kStand);
  EXPECT_EQ(Run(milliseconds(4)).mode, ControlMode::kDamping);
}

TEST(RtCycleConfigTest, SitPoseOutsideTheJointLimitsIsRefused) {
  DaemonConfig daemon = testing::TestDaemonConfig();
  daemon.sit_pose[2] = -3.0;
  try {
    RtCycle cycle(testing::TestRobotConfig(), testing::TestControllerConfig(), daemon);
    FAIL() << "accepted a sit pose outside the limits";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "daemon.sit_pose[2] = -3 rad is outside the limits of joint 2 "
                               "(FR_calf_joint): [-2.775, -0.646]");
  }
}

TEST(RtCycleConfigTest, NonPositiveStandUpDurationIsRefused) {
  config::ControllerConfig controller = testing::TestControllerConfig();
  controller.stand_up.duration_s = 0.0;
  try {
    RtCycle cycle(testing::TestRobotConfig(), controller, testing::TestDaemonConfig());
    FAIL() << "accepted stand_up.duration_s = 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "stand_up.duration_s = 0 is out of range: > 0 s");
  }
}

TEST(StandUpControllerTest, PlanStartsAtTheMeasuredPoseWithoutAJump) {
  StandUpController controller(config::StandUpConfig{});
  hal::RobotState measured;
  JointArray target{};
  for (std::size_t j = 0; j < measured.joints.size(); ++j) {
    measured.joints[j].position = 0.1 * static_cast<double>(j);
    target[j] = -0.2;
  }
  ASSERT_TRUE(controller.Start(measured, target, milliseconds(1000), milliseconds(500)));
  hal::RobotCommand command;
  controller.Step(milliseconds(500), &command);
  EXPECT_DOUBLE_EQ(command.joints[7].position, 0.7);
  EXPECT_DOUBLE_EQ(command.joints[7].velocity, 0.0);
  controller.Step(milliseconds(1000), &command);  // half way: the quintic's midpoint
  EXPECT_NEAR(command.joints[7].position, 0.25, 1e-12);
  EXPECT_NEAR(command.joints[7].velocity, -0.9 * 1.875, 1e-9);  // peak of 30 tau^2 (1-tau)^2
  EXPECT_FALSE(controller.Done(milliseconds(1499)));
  EXPECT_TRUE(controller.Done(milliseconds(1500)));
  controller.Step(milliseconds(2000), &command);
  EXPECT_DOUBLE_EQ(command.joints[7].position, -0.2);
  EXPECT_EQ(command.joints[7].velocity, 0.0);
}

TEST(StandUpControllerTest, StartFromAPoseWithAMissingJointIsRefused) {
  StandUpController controller(config::StandUpConfig{});
  hal::RobotState measured;  // NaN positions: nothing reported
  EXPECT_FALSE(controller.Start(measured, JointArray{}, milliseconds(1000), milliseconds(0)));
}

TEST(StandUpControllerTest, NegativeGainIsRefused) {
  config::StandUpConfig config;
  config.kd = -2.0;
  try {
    StandUpController controller(config);
    FAIL() << "accepted kd = -2";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "stand_up.kd = -2 is out of range: >= 0");
  }
}

TEST(DaemonConfigTest, MpcAgesOutsideTheirRangesAreRefusedWithFieldAndValue) {
  DaemonConfig config = testing::TestDaemonConfig();
  config.mpc_max_age = std::chrono::seconds(3);
  try {
    ValidateDaemonConfig(config);
    ADD_FAILURE() << "mpc_max_age = 3 s accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "daemon.mpc_max_age = 3 s is out of range: (0, 2] s");
  }
  config = testing::TestDaemonConfig();
  config.mpc_first_solution_timeout = std::chrono::nanoseconds(0);
  try {
    ValidateDaemonConfig(config);
    ADD_FAILURE() << "mpc_first_solution_timeout = 0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "daemon.mpc_first_solution_timeout = 0 s is out of range: (0, 10] s");
  }
}

// A direct stop (RtScheduler::RequestStop) is taken in the first cycle that sees it, before the
// cycle's intent; an intent made before it (stops_seen below it) is superseded, not applied.
TEST_F(RtCycleTest, AnIntentMadeBeforeADirectStopIsSupersededAndOneMadeAfterIsApplied) {
  cycle_.SetStopRequests(1);
  Ask(Request::kStand);  // stops_seen 0: made before the stop
  const DaemonState& state = Run(milliseconds(40));
  EXPECT_EQ(state.stops_taken, 1u);
  EXPECT_EQ(state.stop_cycle, 1u);
  EXPECT_EQ(state.superseded_intent, intent_.sequence);
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  Ask(Request::kStand);
  intent_.stops_seen = 1;  // made after it
  EXPECT_EQ(Run(milliseconds(40)).mode, ControlMode::kStandingUp);
  EXPECT_EQ(cycle_.state().superseded_intent, intent_.sequence - 1);
}

// The e-stop's count is taken, and latched, in the first cycle that sees it.
TEST_F(RtCycleTest, AnEStopIsTakenInTheFirstCycleThatSeesIt) {
  Run(milliseconds(40));
  estops_ = 1;
  const DaemonState& state = Run(milliseconds(4));
  EXPECT_TRUE(state.safety.damping);
  EXPECT_EQ(state.estops_taken, 1u);
  EXPECT_EQ(state.estop_cycle, state.cycle);
}

}  // namespace
}  // namespace surefoot::daemon
