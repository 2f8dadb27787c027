#include "daemon/daemon.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;

// Runs a daemon on FakeHardware in a child process until a signal ends it, as surefootd's main
// does. Exit status: the daemon's, or 20 if it did not deactivate the hardware exactly once.
pid_t StartChildDaemon(const std::string& segment) {
  const pid_t child = fork();
  if (child != 0) return child;
  TerminationSignals signals;  // before any thread, as in main
  testing::FakeHardware hardware(testing::LyingPose());
  DaemonConfig config = testing::TestDaemonConfig();
  config.state_segment = segment;
  int status = 30;
  {
    Daemon daemon(hardware, testing::TestRobotConfig(), testing::TestControllerConfig(), config);
    daemon.Start();
    status = daemon.RunUntilSignal(signals);
  }
  _exit(hardware.deactivations() == 1 ? status : 20);
}

// Opens the segment once it exists (the child creates it during Start).
std::optional<ShmStateReader> OpenWhenThere(const std::string& segment) {
  for (int i = 0; i < 300; ++i) {
    try {
      return std::optional<ShmStateReader>(std::in_place, segment);
    } catch (const std::runtime_error&) {
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  return std::nullopt;
}

// Reads states until `done` holds or 3 s pass; returns every mode seen, in order, once each.
template <typename Predicate>
std::vector<ControlMode> WatchModes(const ShmStateReader& reader, Predicate done) {
  std::vector<ControlMode> modes;
  DaemonState state;
  for (int i = 0; i < 3000; ++i) {
    reader.Read(&state);
    if (modes.empty() || modes.back() != state.mode) modes.push_back(state.mode);
    if (done(state)) break;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return modes;
}

int ExitStatus(pid_t child) {
  int status = 0;
  if (waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(DaemonTest, SigtermSitsTheStandingRobotDownAndExitsZero) {
  const std::string segment = "/surefoot-test-sigterm-" + std::to_string(getpid());
  const pid_t child = StartChildDaemon(segment);
  ASSERT_GT(child, 0);
  auto reader = OpenWhenThere(segment);
  ASSERT_TRUE(reader.has_value());
  const auto up = WatchModes(*reader, [](const DaemonState& s) {
    return s.mode == ControlMode::kStanding;
  });
  ASSERT_EQ(up.back(), ControlMode::kStanding);
  kill(child, SIGTERM);
  const std::uint64_t stop_cycle = [&] {
    DaemonState state;
    reader->Read(&state);
    return state.cycle;
  }();
  // The child unlinks the segment at exit; our mapping still shows its last states.
  const auto down = WatchModes(*reader, [&](const DaemonState& s) {
    return s.cycle > stop_cycle && s.mode == ControlMode::kDamping;
  });
  EXPECT_EQ(ExitStatus(child), 0);
  const std::vector<ControlMode> expected = {ControlMode::kStanding, ControlMode::kSittingDown,
                                             ControlMode::kDamping};
  EXPECT_EQ(down, expected);
  DaemonState last;
  reader->Read(&last);
  EXPECT_FALSE(last.safety.damping) << "a controlled sit-down, not a fault";
}

TEST(DaemonTest, SecondSignalDuringTheSitDownDampsAtOnce) {
  const std::string segment = "/surefoot-test-twice-" + std::to_string(getpid());
  const pid_t child = StartChildDaemon(segment);
  ASSERT_GT(child, 0);
  auto reader = OpenWhenThere(segment);
  ASSERT_TRUE(reader.has_value());
  WatchModes(*reader, [](const DaemonState& s) { return s.mode == ControlMode::kStanding; });
  kill(child, SIGINT);
  WatchModes(*reader, [](const DaemonState& s) { return s.mode == ControlMode::kSittingDown; });
  kill(child, SIGINT);
  WatchModes(*reader, [](const DaemonState& s) { return s.safety.reason == Fault::kEStop; });
  EXPECT_EQ(ExitStatus(child), 0);
  DaemonState last;
  reader->Read(&last);
  EXPECT_EQ(last.mode, ControlMode::kDamping);
  EXPECT_EQ(last.safety.reason, Fault::kEStop);
}

TEST(DaemonTest, FailedHalTransitionIsReportedWithTheHalError) {
  testing::FakeHardware hardware(testing::LyingPose());
  hardware.FailTransition("configure", "can0: No such device");
  Daemon daemon(hardware, testing::TestRobotConfig(), testing::TestControllerConfig(),
                testing::TestDaemonConfig());
  try {
    daemon.Start();
    FAIL() << "started without a configured hal";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "hal configure failed: can0: No such device");
  }
}

TEST(DaemonTest, DescribeStateNamesTheModeAndTheLatchedFault) {
  DaemonState state;
  state.mode = ControlMode::kDamping;
  state.cycle = 1234;
  state.safety.damping = true;
  state.safety.reason = Fault::kJointNotReporting;
  state.safety.reason_joint = 4;
  state.safety.faults = FaultBit(Fault::kJointNotReporting) | FaultBit(Fault::kReadError);
  state.timing.period_error = {std::chrono::microseconds(12), std::chrono::microseconds(48),
                               std::chrono::microseconds(300)};
  EXPECT_EQ(DescribeState(state),
            "damping (fault: joint not reporting, joint 4; latched: hal read error, joint not "
            "reporting); cycle 1234; rt period error p50/p99/max 12.0/48.0/300.0 us, cycle time "
            "p99 0.0 us, deadline misses 0");
}

}  // namespace
}  // namespace surefoot::daemon
