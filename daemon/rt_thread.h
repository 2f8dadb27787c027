#pragma once
/// @file
/// Real-time thread helpers: SCHED_FIFO priority and CPU affinity from config, memory locking,
/// stack prefaulting, and a periodic timer on absolute CLOCK_MONOTONIC deadlines with per-loop
/// statistics. Where the system refuses SCHED_FIFO, affinity or mlockall (no privilege), the
/// process prints one clear warning per kind on stderr and runs on without it.

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <thread>

#include "daemon/loop_stats.h"

namespace surefoot::daemon {

/// Scheduling of one thread: a value.
struct ThreadConfig {
  int priority = 0;  ///< SCHED_FIFO priority 1..99; 0 = ordinary scheduling (SCHED_OTHER)
  int cpu = -1;      ///< CPU to pin the thread to, 0..(CPUs - 1); -1 = not pinned
};

/// Throws std::invalid_argument naming `field` (e.g. "daemon.rt"), the value and the allowed
/// range if `config.priority` is outside 0..99 or `config.cpu` is not one of this machine's CPUs.
void ValidateThreadConfig(const ThreadConfig& config, std::string_view field);

/// What became of one requested real-time setting.
enum class RtSetting : unsigned char {
  kNotRequested = 0,
  kApplied,
  kRefused,  ///< the system said no (EPERM, EINVAL, ...): the warning was printed
};
std::string_view ToString(RtSetting setting);

struct ThreadSetup {
  RtSetting scheduling = RtSetting::kNotRequested;
  RtSetting affinity = RtSetting::kNotRequested;
};

/// Applies `config` to the calling thread. Never throws; a refusal is warned about (once per kind
/// and process) and reported in the result.
ThreadSetup ApplyThreadConfig(const ThreadConfig& config, std::string_view thread_name) noexcept;

/// mlockall(MCL_CURRENT | MCL_FUTURE), so that no page fault stalls the rt loop. A refusal is
/// warned about once per process and returned as kRefused.
RtSetting LockMemory() noexcept;

/// Touches `bytes` of the calling thread's stack so that its pages are mapped (and, after
/// LockMemory, locked) before the loop starts. Precondition: bytes <= kMaxStackPrefault.
inline constexpr std::size_t kMaxStackPrefault = 1 << 20;
void PrefaultStack(std::size_t bytes) noexcept;

/// A thread started with a ThreadConfig: an identity (movable, not copyable). The constructor
/// returns once the new thread has applied its scheduling (so `setup()` is final), before `body`
/// runs. The destructor joins (so `body` must return when asked to).
class RtThread {
 public:
  RtThread() = default;
  RtThread(std::string name, const ThreadConfig& config, std::size_t stack_prefault_bytes,
           std::function<void()> body);
  RtThread(RtThread&&) noexcept = default;
  RtThread& operator=(RtThread&&) noexcept = default;
  ~RtThread();

  void Join();
  bool joinable() const { return thread_.joinable(); }
  const ThreadSetup& setup() const { return setup_; }

 private:
  std::thread thread_;
  ThreadSetup setup_;
};

/// CLOCK_MONOTONIC now (the clock of std::chrono::steady_clock on Linux).
std::chrono::nanoseconds MonotonicNow() noexcept;

/// The next deadline of a loop whose cycle for `deadline` ended at `now`: deadline + period, or,
/// where that has passed too, the first deadline after `now`. `missed` counts the deadlines that
/// passed before the work ended (0 when on time); skipping them avoids a burst of catch-up cycles.
struct DeadlineStep {
  std::chrono::nanoseconds next{0};
  std::uint64_t missed = 0;
};
DeadlineStep NextDeadline(std::chrono::nanoseconds deadline, std::chrono::nanoseconds now,
                          std::chrono::nanoseconds period) noexcept;

/// Paces a loop on absolute deadlines (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)) and
/// keeps its LoopStats: a value. Real-time after `Start`: no allocation, no lock; the only
/// syscalls are clock_gettime and clock_nanosleep.
class PeriodicTimer {
 public:
  /// Precondition: period > 0.
  explicit PeriodicTimer(std::chrono::nanoseconds period);

  /// Sets the first deadline to one period from now.
  void Start() noexcept;
  /// Ends the current cycle (counts its compute time, and its deadline miss if the next deadline
  /// has passed), sleeps until the next deadline and counts the wake-up lateness. Returns the
  /// deadline woken for: the cycle's nominal time on CLOCK_MONOTONIC.
  std::chrono::nanoseconds WaitForNextCycle() noexcept;

  const LoopStats& stats() const noexcept { return stats_; }
  std::chrono::nanoseconds period() const noexcept { return stats_.period; }

 private:
  std::chrono::nanoseconds deadline_{0};  // the deadline of the cycle in progress
  std::chrono::nanoseconds woke_{0};      // when that cycle started
  bool in_cycle_ = false;
  LoopStats stats_;
};

}  // namespace surefoot::daemon
