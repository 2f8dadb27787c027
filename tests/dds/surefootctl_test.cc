// The real surefootctl program over loopback: its command line and exit codes, the timeout when
// no daemon answers, and commands against a DdsBridge in this process (fake_robot.h standing in
// for the rest of surefootd): replies, refusals, status, watch, and the walk's dead-man switch.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <signal.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "daemon/dds_bridge.h"
#include "daemon/shm_state.h"
#include "tests/testing/child_process.h"
#include "tests/dds/dds_test_env.h"
#include "tests/dds/fake_robot.h"

namespace surefoot {
namespace {

using daemon::CommandKind;
using daemon::OperatorMode;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::ChildProcess;
using testing::ChildResult;
using testing::RunProgram;

const std::string kSurefootctl = SUREFOOTCTL;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout = seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

TEST(SurefootctlTest, HelpDocumentsTheExitCodes) {
  const ChildResult result = RunProgram({kSurefootctl, "--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_TRUE(Contains(result.out, "Exit codes:"));
  EXPECT_TRUE(Contains(result.out, "3  timeout: no surefootd answered"));
}

TEST(SurefootctlTest, UnknownOptionIsAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "stand", "--bogus"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "unknown option --bogus")) << result.err;
}

TEST(SurefootctlTest, MissingCommandIsAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "--json"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "no command given")) << result.err;
}

TEST(SurefootctlTest, MalformedNumberIsAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "walk", "--dir", "1;0"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "--dir 1;0: expected X,Y")) << result.err;
}

TEST(SurefootctlTest, MapAndBlindTogetherAreAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "walk", "--map", "--blind"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "--map and --blind exclude each other")) << result.err;
}

TEST(SurefootctlTest, BadRobotNameIsAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "--robot", "ali/engo", "stand"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "character '/' is not allowed")) << result.err;
}

TEST(SurefootctlTest, NoDaemonTimesOutWithAClearMessage) {
  const std::string robot = dds::testing::UniqueRobotName("nobody");
  const auto start = std::chrono::steady_clock::now();
  const ChildResult result =
      RunProgram({kSurefootctl, "--robot", robot, "--timeout", "0.5", "stand"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(500));
  EXPECT_TRUE(Contains(result.err, "no surefootd for robot '" + robot + "' answered within 0.5 s"))
      << result.err;
}

TEST(SurefootctlTest, NoDaemonTimesOutInJson) {
  const std::string robot = dds::testing::UniqueRobotName("nobody");
  const ChildResult result =
      RunProgram({kSurefootctl, "--json", "--robot", robot, "--timeout", "0.3", "status"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_TRUE(Contains(result.out, "\"error\":\"timeout\"")) << result.out;
  EXPECT_TRUE(Contains(result.out, "\"robot\":\"" + robot + "\"")) << result.out;
}

TEST(SurefootctlTopTest, ReadsTheStateSegment) {
  const std::string name = "/surefoot-test-top-" + std::to_string(getpid());
  daemon::ShmStateWriter segment(name);
  daemon::DaemonState state;
  state.cycle = 777;
  state.mode = daemon::ControlMode::kStanding;
  state.safety.damping = true;
  state.safety.reason = daemon::Fault::kEStop;
  state.safety.faults = daemon::FaultBit(daemon::Fault::kEStop);
  state.measured.joints[4].position = 0.625;
  segment.Write(state);
  // A live writer: a new state every 4 ms, as the rt loop writes one per cycle.
  std::atomic<bool> writing{true};
  std::thread writer([&] {
    while (writing) {
      segment.Write(state);
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  });
  struct Join {
    std::atomic<bool>& writing;
    std::thread& writer;
    ~Join() {
      writing = false;
      writer.join();
    }
  } join{writing, writer};
  const ChildResult json = RunProgram({kSurefootctl, "top", "--segment", name, "--count", "1", "--json"});
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(Contains(json.out, "\"cycle\":777,")) << json.out;
  EXPECT_TRUE(Contains(json.out, "\"mode\":\"standing\"")) << json.out;
  EXPECT_TRUE(Contains(json.out, "\"fault_text\":\"e-stop\"")) << json.out;
  EXPECT_TRUE(Contains(json.out, "{\"name\":\"FL thigh\",\"q\":0.625,")) << json.out;
  const ChildResult text = RunProgram({kSurefootctl, "top", "--segment", name, "--count", "2", "--rate", "50"});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(Contains(text.out, "mode standing   cycle 777")) << text.out;
  EXPECT_TRUE(Contains(text.out, "safety DAMPING (fault: e-stop; latched: e-stop)")) << text.out;
}

// A daemon killed (or stalled) leaves its last state: top says it is stale, and exits 3.
TEST(SurefootctlTopTest, ASegmentWithoutNewStatesIsStale) {
  const std::string name = "/surefoot-test-top-stale-" + std::to_string(getpid());
  daemon::ShmStateWriter segment(name);
  daemon::DaemonState state;
  state.cycle = 5;
  segment.Write(state);
  const ChildResult result = RunProgram({kSurefootctl, "top", "--segment", name, "--count", "1"});
  EXPECT_EQ(result.exit_code, 3) << result.out;
  EXPECT_TRUE(Contains(result.err, "is stale: no new state from surefootd pid " +
                                       std::to_string(getpid()) + " for 0.5 s"))
      << result.err;
  EXPECT_FALSE(Contains(result.out, "cycle 5")) << "showed the stale state as live";
}

TEST(SurefootctlTest, ALeaseTheDaemonWouldNotMatchIsAUsageError) {
  const ChildResult result = RunProgram({kSurefootctl, "--lease", "5", "stand"});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_TRUE(Contains(result.err, "out of range [0.05, 1] s")) << result.err;
}

TEST(SurefootctlTopTest, NoSegmentIsExitCodeThree) {
  const ChildResult result =
      RunProgram({kSurefootctl, "top", "--segment", "/surefoot-test-none-" + std::to_string(getpid())});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_TRUE(Contains(result.err, "cannot open it")) << result.err;
}

// surefootctl against a bridge in this process, on the default domain as surefootd would be.
class SurefootctlBridgeTest : public ::testing::Test {
 protected:
  SurefootctlBridgeTest() {
    config_.robot = dds::testing::UniqueRobotName("ctl");
    config_.telemetry_rate_hz = 50.0;
    config_.log = false;
    bridge_ = std::make_unique<daemon::DdsBridge>(config_, robot_.Hooks());
    bridge_->Start();
  }

  std::vector<std::string> Command(std::initializer_list<std::string> args) const {
    std::vector<std::string> argv = {kSurefootctl, "--robot", config_.robot, "--timeout", "5"};
    argv.insert(argv.end(), args);
    return argv;
  }

  ChildResult Ctl(std::initializer_list<std::string> args) { return RunProgram(Command(args)); }

  void Stand() {
    const ChildResult result = Ctl({"stand"});
    ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
    ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
  }

  // Starts `surefootctl walk ARGS` and waits until the robot walks and the client has its reply.
  std::unique_ptr<ChildProcess> StartWalk(std::initializer_list<std::string> args) {
    std::vector<std::string> argv = Command({"walk"});
    argv.insert(argv.end(), args);
    auto walk = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(Eventually([&] {
      return robot_.mode() == OperatorMode::kWalking && Contains(walk->Peek().out, "walk: accepted");
    })) << walk->Peek().out << walk->Peek().err;
    return walk;
  }

  daemon::BridgeConfig config_;
  daemon::testing::FakeRobot robot_;
  std::unique_ptr<daemon::DdsBridge> bridge_;
};

TEST_F(SurefootctlBridgeTest, StandIsAccepted) {
  const ChildResult result = Ctl({"stand"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // Answered once taken: the robot is standing up by then.
  EXPECT_EQ(result.out, "stand: accepted: stand (mode now STANDING_UP)\n");
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
}

TEST_F(SurefootctlBridgeTest, ReplyInJson) {
  const ChildResult result = Ctl({"--json", "stand"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(Contains(result.out, "\"type\":\"reply\"")) << result.out;
  EXPECT_TRUE(Contains(result.out, "\"accepted\":true,\"reason\":\"none\"")) << result.out;
  EXPECT_TRUE(Contains(result.out, "\"sequence\":1,")) << result.out;
}

TEST_F(SurefootctlBridgeTest, WalkWhileDampedIsRefusedWithoutEffect) {
  const ChildResult result = Ctl({"walk"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.out,
            "walk: refused (illegal-transition): walk is not allowed in mode DAMPED: allowed in "
            "STANDING, WALKING\n");
  EXPECT_TRUE(robot_.received().empty());
  EXPECT_EQ(robot_.mode(), OperatorMode::kDamped);
}

TEST_F(SurefootctlBridgeTest, NaNSpeedIsRefusedWithoutEffect) {
  Stand();
  const ChildResult result = Ctl({"walk", "--speed", "nan"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.out, "refused (not-finite): walk.speed = nan is not a finite number"))
      << result.out;
  EXPECT_EQ(robot_.mode(), OperatorMode::kStanding);
  EXPECT_EQ(robot_.received().size(), 1u);
}

TEST_F(SurefootctlBridgeTest, SpeedOutOfRangeIsRefused) {
  Stand();
  const ChildResult result = Ctl({"--json", "walk", "--speed", "5"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.out, "\"reason\":\"out-of-range\"")) << result.out;
  EXPECT_TRUE(Contains(result.out, "walk.speed = 5 m/s is out of range: (0, 0.1] m/s")) << result.out;
  EXPECT_EQ(robot_.mode(), OperatorMode::kStanding);
}

TEST_F(SurefootctlBridgeTest, EStopLatchesUntilReset) {
  Stand();
  EXPECT_EQ(Ctl({"estop"}).exit_code, 0);
  EXPECT_EQ(robot_.estops(), 1);
  EXPECT_EQ(robot_.mode(), OperatorMode::kFault);
  const ChildResult refused = Ctl({"stand"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_TRUE(Contains(refused.out, "refused (fault-latched)")) << refused.out;
  EXPECT_EQ(Ctl({"reset"}).exit_code, 0);
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kDamped; }));
}

TEST_F(SurefootctlBridgeTest, StatusShowsTheMode) {
  Stand();
  const ChildResult text = Ctl({"status"});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(Contains(text.out, "robot " + config_.robot + ": STANDING")) << text.out;
  const ChildResult json = Ctl({"--json", "status"});
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(Contains(json.out, "\"mode\":\"STANDING\"")) << json.out;
}

TEST_F(SurefootctlBridgeTest, WatchPrintsTheLinesAskedFor) {
  const ChildResult result = Ctl({"watch", "--rate", "20", "--count", "3"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  int lines = 0;
  for (std::size_t at = result.out.find("DAMPED"); at != std::string::npos;
       at = result.out.find("DAMPED", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 3) << result.out;
}

TEST_F(SurefootctlBridgeTest, WalkStopsTheRobotOnCtrlC) {
  Stand();
  auto walk = StartWalk({"--dir", "0,1", "--blind"});
  EXPECT_FALSE(robot_.last_received().walk.use_map);
  EXPECT_DOUBLE_EQ(robot_.last_received().walk.direction_B[1], 1.0);
  walk->Signal(SIGINT);
  const ChildResult result = walk->Wait(seconds(10));
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_TRUE(Contains(result.out, "stop: accepted")) << result.out;
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
  // The walking operator's stop takes the direct path to the rt loop, not the queue.
  EXPECT_EQ(robot_.stops(), 1);
  EXPECT_EQ(robot_.last_received().kind, CommandKind::kWalk);
}

// The lease: 0.8 s, not shorter. With 0.2 s a loaded 2-core machine (CI beside two simulation
// suites) once delayed the walker's own liveliness past its lease before the test saw the walk
// start: the bridge rightly stopped that walk, and the test failed for a reason it does not test.
TEST_F(SurefootctlBridgeTest, KilledWalkerIsStoppedByTheBridge) {
  Stand();
  auto walk = StartWalk({"--lease", "0.8"});
  walk->Signal(SIGKILL);
  walk->Wait(seconds(5));
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }, seconds(3)));
  EXPECT_EQ(robot_.stops(), 1);  // the bridge's own stop, direct
  EXPECT_EQ(bridge_->stats().operator_losses, 1u);
}

TEST_F(SurefootctlBridgeTest, FrozenWalkerIsStoppedAndThenEndsWithCodeFive) {
  Stand();
  auto walk = StartWalk({"--lease", "0.8"});  // as above
  walk->Signal(SIGSTOP);
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }, seconds(3)));
  EXPECT_EQ(robot_.stops(), 1);
  walk->Signal(SIGCONT);
  const ChildResult result = walk->Wait(seconds(10));
  EXPECT_EQ(result.exit_code, 5) << result.out << result.err;
  // Its first telemetry after the freeze may be from before the robot stood.
  EXPECT_TRUE(Contains(result.err, "the walk ended without this client")) << result.err;
}

TEST_F(SurefootctlBridgeTest, WalkStoppedByAnotherOperatorEndsWithCodeFive) {
  Stand();
  auto walk = StartWalk({"--map"});
  EXPECT_TRUE(robot_.last_received().walk.use_map);
  EXPECT_EQ(Ctl({"stop"}).exit_code, 0);
  const ChildResult result = walk->Wait(seconds(10));
  EXPECT_EQ(result.exit_code, 5) << result.out << result.err;
  EXPECT_EQ(bridge_->stats().operator_losses, 0u);
}

}  // namespace
}  // namespace surefoot
