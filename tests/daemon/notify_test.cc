#include "daemon/notify.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "daemon/daemon.h"
#include "tests/daemon/fake_hardware.h"
#include "tests/daemon/notify_socket.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using testing::CountContaining;

// Checks the messages from the start of a stall: one STATUS= line says so, at most two pings
// that were under way come before it, and none after it.
void ExpectPingsStopped(const std::vector<std::string>& messages) {
  const auto status = std::find_if(messages.begin(), messages.end(), [](const std::string& m) {
    return m.find("STATUS=rt loop stalled at cycle ") != std::string::npos;
  });
  ASSERT_NE(status, messages.end()) << "no STATUS= line about the stall";
  EXPECT_LE(CountContaining({messages.begin(), status}, "WATCHDOG=1"), 2);
  EXPECT_EQ(CountContaining({status + 1, messages.end()}, "WATCHDOG=1"), 0);
  EXPECT_EQ(CountContaining(messages, "STATUS=rt loop stalled"), 1);
}

class NotifyTest : public ::testing::Test {
 protected:
  NotifyTest() {
    setenv("WATCHDOG_USEC", "100000", 1);  // pings every 50 ms
    unsetenv("WATCHDOG_PID");
  }
  ~NotifyTest() override { unsetenv("WATCHDOG_USEC"); }

  testing::NotifySocket socket_;
};

TEST_F(NotifyTest, WatchdogIntervalComesFromTheEnvironment) {
  ASSERT_TRUE(WatchdogInterval().has_value());
  EXPECT_EQ(*WatchdogInterval(), std::chrono::microseconds(100000));
  unsetenv("WATCHDOG_USEC");
  EXPECT_FALSE(WatchdogInterval().has_value());
}

TEST_F(NotifyTest, PingerPingsWhileProgressAdvancesAndStopsWhenItStalls) {
  ASSERT_TRUE(socket_.ok());
  std::atomic<std::uint64_t> progress{0};
  std::atomic<bool> advancing{true};
  std::atomic<bool> stop{false};
  std::thread counter([&] {
    while (!stop) {
      if (advancing) ++progress;
      std::this_thread::sleep_for(milliseconds(5));
    }
  });
  {
    WatchdogPinger pinger(std::chrono::microseconds(100000), [&] { return progress.load(); });
    EXPECT_GE(CountContaining(socket_.ReceiveFor(milliseconds(400)), "WATCHDOG=1"), 4);
    advancing = false;
    ExpectPingsStopped(socket_.ReceiveFor(milliseconds(500)));
    advancing = true;
    EXPECT_GE(CountContaining(socket_.ReceiveFor(milliseconds(300)), "WATCHDOG=1"), 2);
  }
  stop = true;
  counter.join();
}

// The daemon end to end: READY=1 once activated and cycling, WATCHDOG=1 while the rt loop runs,
// none while hal Read blocks the rt loop, STOPPING=1 on shutdown.
TEST_F(NotifyTest, DaemonIsReadyPingsAndStopsPingingWhenTheRtLoopStalls) {
  ASSERT_TRUE(socket_.ok());
  testing::FakeHardware hardware(testing::LyingPose());
  Daemon daemon(hardware, testing::TestRobotConfig(), testing::TestControllerConfig(),
                testing::TestDaemonConfig());
  daemon.Start();
  const auto ready = socket_.Receive(milliseconds(1000));
  ASSERT_TRUE(ready.has_value());
  EXPECT_EQ(ready->rfind("READY=1\nSTATUS=", 0), 0u) << *ready;
  EXPECT_NE(ready->find("; cycle "), std::string::npos) << *ready;

  EXPECT_GE(CountContaining(socket_.ReceiveFor(milliseconds(400)), "WATCHDOG=1"), 4);
  hardware.SetStall(true);
  ExpectPingsStopped(socket_.ReceiveFor(milliseconds(500)));
  hardware.SetStall(false);
  EXPECT_GE(CountContaining(socket_.ReceiveFor(milliseconds(300)), "WATCHDOG=1"), 2);

  EXPECT_TRUE(daemon.Shutdown());
  EXPECT_GE(CountContaining(socket_.ReceiveFor(milliseconds(100)), "STOPPING=1"), 1);
  EXPECT_EQ(hardware.deactivations(), 1);
}

}  // namespace
}  // namespace surefoot::daemon
