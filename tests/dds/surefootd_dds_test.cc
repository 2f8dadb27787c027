// A real surefootd (--hal sim: the ODE robot in process, paced by the wall clock) commanded by
// the real surefootctl over loopback DDS: stand, stop, e-stop, damp, and refused commands
// answered with their reason and without effect. The robot's state is read from the daemon's
// shared-memory segment (what the rt loop did) and from `surefootctl status --json` (what an
// operator sees). Commands surefootctl cannot send (stale, replayed) come from a test-side
// writer (test_operator.h). Each test starts its own daemon in a partition of its own.
//
// Walking: the crawl MPC without probing (walk --no-probe) and the probing walk (walk):
// surefootctl walk stays in the foreground as the operator's dead-man switch, and losing it
// (SIGKILL: its liveliness lease runs out) stops the robot; return-safe ends a probing walk.

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "config/config_loader.h"
#include "daemon/shm_state.h"
#include "tests/testing/child_process.h"
#include "tests/dds/dds_test_env.h"
#include "tests/dds/surefootd_harness.h"
#include "tests/dds/test_operator.h"

namespace surefoot {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::ChildProcess;
using testing::ChildResult;
using testing::Contains;
using testing::Eventually;
using testing::JsonField;
using testing::RunProgram;

const std::string kSurefootd = SUREFOOTD;
const std::string kSurefootctl = SUREFOOTCTL;

// surefootd on the flat scenario with its own robot name and state segment.
class SurefootdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = dds::testing::UniqueRobotName("surefootd");
    segment_name_ = "/surefoot-test-dds-" + std::to_string(getpid());
    daemon_ = std::make_unique<ChildProcess>(
        testing::SurefootdSimArgs(kSurefootd, robot_, segment_name_));
    ASSERT_TRUE(Eventually([this] { return Status().exit_code == 0; }, seconds(10)))
        << "surefootd did not answer:\n" << Log();
    segment_.emplace(segment_name_);
  }

  void TearDown() override {
    if (!daemon_) return;
    daemon_->Signal(SIGTERM);
    const ChildResult result = daemon_->Wait(seconds(8));
    EXPECT_EQ(result.exit_code, 0) << result.err;
  }

  std::string Log() { return daemon_ ? daemon_->Peek().err : ""; }

  ChildResult Ctl(std::vector<std::string> args) {
    std::vector<std::string> line{kSurefootctl, "--json", "--robot", robot_, "--timeout", "2"};
    line.insert(line.end(), args.begin(), args.end());
    return RunProgram(line, seconds(10));
  }
  ChildResult Status() { return Ctl({"status"}); }
  std::string Mode() { return JsonField(Status().out, "mode"); }

  daemon::DaemonState State() const {
    daemon::DaemonState state;
    segment_->Read(&state);
    return state;
  }

  // Stands the robot up and waits until it stands on the WBC (surefootd hands the standing
  // robot over); returns the seconds from the command to the rt loop's kBalancing.
  double StandUp() {
    const auto start = std::chrono::steady_clock::now();
    const ChildResult stand = Ctl({"stand"});
    EXPECT_EQ(stand.exit_code, 0) << stand.out << stand.err;
    EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                           seconds(8)))
        << Log();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  std::string robot_;
  std::string segment_name_;
  std::unique_ptr<ChildProcess> daemon_;
  std::optional<daemon::ShmStateReader> segment_;
};

TEST_F(SurefootdTest, StartsDampedUntilCommanded) {
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
  EXPECT_EQ(Mode(), "DAMPED");
}

TEST_F(SurefootdTest, StandCommandStandsTheRobotAndTheWbcHoldsItAtTheStandHeight) {
  const double seconds_to_stand = StandUp();
  RecordProperty("seconds_stand_to_standing", std::to_string(seconds_to_stand));
  std::printf("stand -> standing: %.2f s\n", seconds_to_stand);
  const config::RobotConfig robot = config::LoadRobotConfig("config/robot.yaml");
  const config::ControllerConfig controller = config::LoadControllerConfig("config/controller.yaml");
  std::this_thread::sleep_for(seconds(2));  // the WBC's height transition
  const daemon::DaemonState state = State();
  ASSERT_TRUE(state.estimate.valid);
  EXPECT_NEAR(state.estimate.p_WB[2], controller.gait.nominal_height_m, 0.01);
  for (int j = 0; j < hal::kNumJoints; ++j) {
    // The WBC stands at the gait's height, a little lower than the joint-space stance.
    const auto i = static_cast<std::size_t>(j);
    EXPECT_NEAR(state.measured.joints[i].position, robot.nominal_stance[i], 0.15) << "joint " << j;
  }
  const ChildResult status = Status();
  EXPECT_EQ(JsonField(status.out, "mode"), "STANDING") << status.out;
  EXPECT_EQ(JsonField(status.out, "applied_command_id"), "1") << status.out;
}

TEST_F(SurefootdTest, StopWhileStandingHoldsTheStance) {
  StandUp();
  const ChildResult stop = Ctl({"stop"});
  ASSERT_EQ(stop.exit_code, 0) << stop.out;
  EXPECT_EQ(JsonField(stop.out, "accepted"), "true") << stop.out;
  const std::string id = JsonField(stop.out, "command_id");
  EXPECT_TRUE(Eventually([&] { return JsonField(Status().out, "applied_command_id") == id; },
                         seconds(2)));
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(State().mode, daemon::ControlMode::kBalancing);
  EXPECT_FALSE(State().safety.damping);
}

TEST_F(SurefootdTest, EStopDampsAtOnce) {
  StandUp();
  const ChildResult estop = Ctl({"estop"});
  ASSERT_EQ(estop.exit_code, 0) << estop.out;
  // Latched before the reply was written: the rt loop damps by the time surefootctl is done.
  const daemon::DaemonState state = State();
  EXPECT_TRUE(state.safety.damping);
  EXPECT_EQ(state.safety.reason, daemon::Fault::kEStop);
  for (const hal::JointCommand& joint : state.command.joints) {
    EXPECT_EQ(joint.mode, hal::CommandMode::kDamping);
  }
  const ChildResult status = Status();
  EXPECT_EQ(JsonField(status.out, "mode"), "FAULT") << status.out;
  EXPECT_EQ(JsonField(status.out, "fault_text"), "e-stop") << status.out;
}

TEST_F(SurefootdTest, ResetAfterEStopClearsTheFault) {
  ASSERT_EQ(Ctl({"estop"}).exit_code, 0);
  ASSERT_TRUE(Eventually([this] { return Mode() == "FAULT"; }, seconds(2)));
  const ChildResult reset = Ctl({"reset"});
  EXPECT_EQ(reset.exit_code, 0) << reset.out;
  EXPECT_TRUE(Eventually([this] { return Mode() == "DAMPED"; }, seconds(2))) << Log();
  EXPECT_FALSE(State().safety.damping);
}

TEST_F(SurefootdTest, DampSitsDownThenDamps) {
  StandUp();
  const ChildResult damp = Ctl({"damp"});
  ASSERT_EQ(damp.exit_code, 0) << damp.out;
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kSittingDown; },
                         seconds(1)));
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kDamping; },
                         seconds(5)));
  EXPECT_FALSE(State().safety.damping);  // a controlled sit-down, not a fault
}

// A refused command: exit code 1, the reason and text in the reply, and the robot still as it
// was (no command applied, still damped).
void ExpectRefused(const ChildResult& result, const std::string& reason, const std::string& text) {
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  EXPECT_EQ(JsonField(result.out, "accepted"), "false") << result.out;
  EXPECT_EQ(JsonField(result.out, "reason"), reason) << result.out;
  EXPECT_TRUE(Contains(JsonField(result.out, "text"), text)) << result.out;
}

TEST_F(SurefootdTest, RefusesNaNWithoutEffect) {
  ExpectRefused(Ctl({"walk", "--speed", "nan"}), "not-finite", "walk.speed = nan is not a finite");
  EXPECT_EQ(JsonField(Status().out, "applied_command_id"), "0");
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
}

TEST_F(SurefootdTest, RefusesOutOfRangeWithoutEffect) {
  ExpectRefused(Ctl({"walk", "--speed", "5"}), "out-of-range", "walk.speed = 5 m/s is out of range");
  EXPECT_EQ(JsonField(Status().out, "applied_command_id"), "0");
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
}

TEST_F(SurefootdTest, RefusesIllegalTransitionWithoutEffect) {
  ExpectRefused(Ctl({"stop"}), "illegal-transition", "stop is not allowed in mode DAMPED");
  EXPECT_EQ(JsonField(Status().out, "applied_command_id"), "0");
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
}

TEST_F(SurefootdTest, ReturnSafeIsRefusedWithoutAProbingWalk) {
  StandUp();
  ExpectRefused(Ctl({"return-safe"}), "illegal-transition",
                "return-safe is not allowed in mode STANDING");
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kBalancing);
  EXPECT_EQ(JsonField(Status().out, "applied_command_id"), "1");  // the stand
}

// The paper's probing walk through the real interfaces: `surefootctl walk` (probing is the
// default) runs the state machine on the daemon's mpc thread and the stride TO on its planner
// thread; the probes reach `surefootctl watch` as probe reports and events, and the state
// segment carries each leg's phase; `surefootctl return-safe` puts the probing foot back on its
// safe foothold and stops the walk standing.
TEST_F(SurefootdTest, ProbingWalkProbesAndReturnSafeStopsIt) {
  StandUp();
  ChildProcess watch({kSurefootctl, "--json", "--robot", robot_, "--timeout", "5", "watch",
                      "--rate", "1"});
  ChildProcess walk({kSurefootctl, "--json", "--robot", robot_, "--timeout", "2", "walk"});
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kWalking; },
                         seconds(3)))
      << Log() << walk.Peek().out << walk.Peek().err;
  EXPECT_TRUE(State().walk.probe);
  // The first leg's turn: the TO, the move, the swing and the first probe (a few seconds).
  ASSERT_TRUE(Eventually([this] { return State().walk.probing.probes >= 1; }, seconds(30)))
      << Log();
  const daemon::DaemonState during = State();
  EXPECT_TRUE(during.walk.probing.active);
  EXPECT_GE(during.walk.probing.probing_leg, 0);
  EXPECT_EQ(during.walk.fallbacks, 0u);
  ASSERT_TRUE(Eventually([&] { return Contains(watch.Peek().out, "\"type\":\"probe_report\""); },
                         seconds(5)))
      << watch.Peek().out << watch.Peek().err;
  EXPECT_TRUE(Contains(watch.Peek().out, "\"kind\":\"probe-phase\"")) << watch.Peek().out;
  // Return-safe: accepted during the probing walk, then the walk ends standing.
  const ChildResult back = Ctl({"return-safe"});
  EXPECT_EQ(back.exit_code, 0) << back.out << back.err;
  EXPECT_EQ(JsonField(back.out, "accepted"), "true") << back.out;
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                         seconds(15)))
      << Log();
  EXPECT_FALSE(State().safety.damping);
  EXPECT_TRUE(Eventually([&] { return Contains(watch.Peek().out, "\"kind\":\"walk-stopped\""); },
                         seconds(5)))
      << watch.Peek().out;
  EXPECT_TRUE(Contains(watch.Peek().out, "operator return-safe")) << watch.Peek().out;
  // The walking client sees its walk end without it.
  const ChildResult ended = walk.Wait(seconds(10));
  EXPECT_NE(ended.exit_code, 0) << ended.out << ended.err;
  watch.Signal(SIGINT);
  watch.Wait(seconds(5));
}

TEST_F(SurefootdTest, RefusesAWalkFasterThanTheCrawlWithoutEffect) {
  StandUp();
  ExpectRefused(Ctl({"walk", "--no-probe", "--speed", "0.05"}), "out-of-range",
                "walk.speed = 0.05 m/s is out of range");
  ExpectRefused(Ctl({"walk", "--no-probe", "--yaw-rate", "0.1"}), "out-of-range",
                "walk.yaw_rate = 0.1 rad/s is out of range");
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kBalancing);
}

// The estimated base position (odometry) from the segment.
double EstimatedX(const daemon::DaemonState& state) { return state.estimate.p_WB[0]; }

TEST_F(SurefootdTest, WalkCrawlsForwardAndCtrlCOnTheClientStopsItStanding) {
  StandUp();
  const double x0 = EstimatedX(State());
  ChildProcess walk({kSurefootctl, "--json", "--robot", robot_, "--timeout", "2", "walk",
                     "--no-probe"});
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kWalking; },
                         seconds(3)))
      << Log() << walk.Peek().out << walk.Peek().err;
  EXPECT_TRUE(Eventually([this] { return Mode() == "WALKING"; }, seconds(2)));
  // A stride (4 s) moves the base 10 cm: after about one, it has moved forward.
  std::this_thread::sleep_for(seconds(5));
  daemon::DaemonState state = State();
  EXPECT_EQ(state.mode, daemon::ControlMode::kWalking) << Log();
  EXPECT_EQ(state.walk.fallbacks, 0u);
  EXPECT_GT(state.walk.tracked_solution, 0u);
  EXPECT_GT(EstimatedX(state) - x0, 0.04) << "walked " << EstimatedX(state) - x0 << " m";
  walk.Signal(SIGINT);  // the operator's Ctrl-C: stop
  const ChildResult ended = walk.Wait(seconds(10));
  EXPECT_EQ(ended.exit_code, 0) << ended.out << ended.err;
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                         seconds(6)))
      << Log();
  EXPECT_EQ(Mode(), "STANDING");
  EXPECT_FALSE(State().safety.damping);
}

// The estimated feet's mean position along x, m.
double MeanFootX(const daemon::DaemonState& state) {
  double x = 0.0;
  for (const auto& p : state.estimate.p_WF) x += 0.25 * p[0];
  return x;
}

// The walk's speed is what the crawl walks at: a quarter of the pace (config/controller.yaml's
// gait: 0.1 m per 4 s stride, one swing per second) takes steps of a quarter length, so standing
// to standing the feet move the speed times the swings made, about one a second.
TEST_F(SurefootdTest, AWalkAtAQuarterOfThePaceTakesQuarterSteps) {
  StandUp();
  const double speed = 0.025 / 4.0;
  const double x0 = MeanFootX(State());
  const double offset0 = EstimatedX(State()) - x0;  // the base less the feet's centre, standing
  ChildProcess walk({kSurefootctl, "--json", "--robot", robot_, "--timeout", "2", "walk",
                     "--no-probe", "--speed", "0.00625"});
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kWalking; },
                         seconds(3)))
      << Log() << walk.Peek().out << walk.Peek().err;
  const auto start = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(seconds(10));
  walk.Signal(SIGINT);
  const ChildResult ended = walk.Wait(seconds(10));
  EXPECT_EQ(ended.exit_code, 0) << ended.out << ended.err;
  EXPECT_TRUE(Contains(ended.out, "at 0.00625 m/s")) << ended.out;  // the reply says it
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                         seconds(6)))
      << Log();
  const double walked_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The feet's mean advance, standing: each swing moves one foot a step, so a quarter step per
  // swing (the base sways +-9 cm into each swing's support triangle). Swings: one per second
  // from 0.5 s, the one in progress at the stop finished; at the pace the same time would have
  // moved them four times as far.
  const double moved = MeanFootX(State()) - x0;
  EXPECT_GT(moved, speed * (10.0 - 2.0)) << "moved " << moved << " m in " << walked_s << " s";
  EXPECT_LT(moved, speed * (walked_s + 2.0)) << "moved " << moved << " m in " << walked_s << " s";
  // The stop ends with the base over the feet again (the walker's standing pose over the feet's
  // centre), not where the last swing's support triangle had it (up to 9 cm off). Measured: 0.3
  // cm behind the feet's centre, where the stand-up had it 3.4 cm ahead (the two standing poses
  // differ by that much; not examined further).
  EXPECT_NEAR(EstimatedX(State()) - MeanFootX(State()), 0.0, 0.015) << "standing: " << offset0;
}

TEST_F(SurefootdTest, LosingTheWalkingOperatorStopsTheRobot) {
  StandUp();
  ChildProcess walk({kSurefootctl, "--json", "--robot", robot_, "--timeout", "2", "--lease",
                     "0.5", "walk", "--no-probe"});
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kWalking; },
                         seconds(3)))
      << Log() << walk.Peek().out << walk.Peek().err;
  std::this_thread::sleep_for(seconds(1));
  walk.Signal(SIGKILL);  // the operator vanishes without a word: only its lease runs out
  walk.Wait(seconds(5));
  // The bridge's own stop (the swing in progress ends, which may take no time at all in a
  // four-leg phase), then standing on the WBC: not a fault.
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                         seconds(6)))
      << Log();
  EXPECT_FALSE(State().safety.damping);
  EXPECT_TRUE(Contains(Log(), "is no longer alive: stop and stand")) << Log();
}

// A writer of the test's own (surefootctl stamps every command now and numbers it afresh).
class SurefootdOperatorTest : public SurefootdTest {
 protected:
  void SetUp() override {
    SurefootdTest::SetUp();
    if (HasFatalFailure()) return;
    operator_.emplace(domain_.id(), robot_);
    ASSERT_TRUE(operator_->Connect()) << Log();
  }

  dds::testing::LoopbackDomain domain_{1};
  std::optional<dds::testing::TestOperator> operator_;
};

TEST_F(SurefootdOperatorTest, RefusesAStaleCommandWithoutEffect) {
  surefoot_Command stand = operator_->Make(surefoot_CMD_STAND);
  stand.stamp_ns -= 2'000'000'000;  // 2 s old
  const std::optional<surefoot_Reply> reply = operator_->Send(stand);
  ASSERT_TRUE(reply.has_value()) << Log();
  EXPECT_FALSE(reply->accepted);
  EXPECT_EQ(reply->reason, surefoot_REASON_STALE);
  EXPECT_TRUE(Contains(reply->text, "s old: more than max_age 0.5 s")) << reply->text;
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
}

TEST_F(SurefootdOperatorTest, RefusesAReplayedSequenceNumberWithoutEffect) {
  const surefoot_Command damp = operator_->Make(surefoot_CMD_DAMP);
  const std::optional<surefoot_Reply> first = operator_->Send(damp);
  ASSERT_TRUE(first.has_value()) << Log();
  ASSERT_TRUE(first->accepted) << first->text;
  surefoot_Command stand = operator_->Make(surefoot_CMD_STAND);
  stand.sequence_number = damp.sequence_number;  // a new stamp, the old number
  const std::optional<surefoot_Reply> replayed = operator_->Send(stand);
  ASSERT_TRUE(replayed.has_value()) << Log();
  EXPECT_FALSE(replayed->accepted);
  EXPECT_EQ(replayed->reason, surefoot_REASON_REPLAYED);
  EXPECT_TRUE(Contains(replayed->text, "does not increase")) << replayed->text;
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
}

}  // namespace
}  // namespace surefoot
