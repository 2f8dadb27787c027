#include "daemon/rt_thread.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;

std::string ValidationMessage(const ThreadConfig& config) {
  try {
    ValidateThreadConfig(config, "daemon.rt");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(ThreadConfigTest, PriorityOutOfRangeIsRefusedWithTheValue) {
  EXPECT_EQ(ValidationMessage({100, -1}),
            "daemon.rt.priority = 100 is out of range: 0 (ordinary scheduling) or 1..99 "
            "(SCHED_FIFO)");
}

TEST(ThreadConfigTest, CpuThatDoesNotExistIsRefusedWithTheRange) {
  const std::string message = ValidationMessage({10, 4096});
  EXPECT_NE(message.find("daemon.rt.cpu = 4096 is not a CPU of this machine: -1 (not pinned) or 0.."),
            std::string::npos)
      << message;
}

TEST(RtThreadTest, PinnedThreadRunsOnItsCpu) {
  std::atomic<int> cpu{-2};
  {
    RtThread thread("pinned", {0, 0}, 64 * 1024, [&] { cpu = sched_getcpu(); });
    EXPECT_EQ(thread.setup().affinity, RtSetting::kApplied);
    EXPECT_EQ(thread.setup().scheduling, RtSetting::kNotRequested);
  }
  EXPECT_EQ(cpu.load(), 0);
}

// The sanitizer runtimes (AddressSanitizer's, ThreadSanitizer's) replace mlockall with a no-op
// that succeeds.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kMlockallIsReal = false;
#else
constexpr bool kMlockallIsReal = true;
#endif

// In a child process without privilege (uid nobody, RLIMIT_RTPRIO and RLIMIT_MEMLOCK 0), asks
// twice for SCHED_FIFO and mlockall; the child's stderr and exit code come back.
TEST(RtThreadTest, RefusedSchedulingAndMemoryLockWarnOnceAndRunOn) {
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(pipe_fds[1], STDERR_FILENO);
    const rlimit none{0, 0};
    setrlimit(RLIMIT_RTPRIO, &none);
    setrlimit(RLIMIT_MEMLOCK, &none);
    if (geteuid() == 0 && setuid(65534) != 0) _exit(10);
    int refused = 0;
    for (int i = 0; i < 2; ++i) {
      refused += ApplyThreadConfig({50, -1}, "rt").scheduling == RtSetting::kRefused;
      refused += LockMemory() == RtSetting::kRefused;
    }
    _exit(refused);
  }
  close(pipe_fds[1]);
  std::string output;
  char buffer[512];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) {
    output.append(buffer, static_cast<std::size_t>(n));
  }
  close(pipe_fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kMlockallIsReal ? 4 : 2)
      << "every request refused; stderr:\n" << output;
  auto occurrences = [&](const std::string& text) {
    int count = 0;
    for (auto at = output.find(text); at != std::string::npos; at = output.find(text, at + 1)) {
      ++count;
    }
    return count;
  };
  EXPECT_EQ(occurrences("surefootd: warning: SCHED_FIFO refused (Operation not permitted)"), 1)
      << output;
  EXPECT_EQ(occurrences("surefootd: warning: mlockall refused"), kMlockallIsReal ? 1 : 0)
      << output;
}

TEST(NextDeadlineTest, CycleOnTimeGoesToTheNextPeriod) {
  const DeadlineStep step = NextDeadline(milliseconds(100), milliseconds(103), milliseconds(4));
  EXPECT_EQ(step.next, milliseconds(104));
  EXPECT_EQ(step.missed, 0u);
}

TEST(NextDeadlineTest, OverrunSkipsThePassedDeadlinesAndCountsThem) {
  // Work for the deadline at 100 ms ended at 110 ms: 104 and 108 passed, 112 is next.
  const DeadlineStep step = NextDeadline(milliseconds(100), milliseconds(110), milliseconds(4));
  EXPECT_EQ(step.next, milliseconds(112));
  EXPECT_EQ(step.missed, 2u);
}

TEST(PeriodicTimerTest, WakesOnWholePeriodsAfterTheStart) {
  PeriodicTimer timer(milliseconds(2));
  timer.Start();
  const auto first = timer.WaitForNextCycle();
  EXPECT_GE(MonotonicNow(), first);
  for (int i = 1; i <= 5; ++i) {
    const auto deadline = timer.WaitForNextCycle();
    EXPECT_EQ((deadline - first) % milliseconds(2), milliseconds(0));
    EXPECT_GE(MonotonicNow(), deadline);
  }
  EXPECT_EQ(timer.stats().cycles, 5u);
  EXPECT_EQ(timer.stats().period_error.count(), 6u);
  EXPECT_EQ(timer.stats().cycle_time.count(), 5u);
}

TEST(PeriodicTimerTest, OverrunningCycleCountsDeadlineMisses) {
  PeriodicTimer timer(milliseconds(10));
  timer.Start();
  timer.WaitForNextCycle();
  std::this_thread::sleep_for(milliseconds(25));  // the work overruns two deadlines at least
  timer.WaitForNextCycle();
  EXPECT_GE(timer.stats().deadline_misses, 2u);
  EXPECT_GE(timer.stats().cycle_time.max(), milliseconds(25));
}

}  // namespace
}  // namespace surefoot::daemon
