#include "daemon/rt_thread.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <stdexcept>

namespace surefoot::daemon {
namespace {

// One warning per kind and process: the daemon says so once and runs on.
std::atomic<bool> warned_scheduling{false};
std::atomic<bool> warned_affinity{false};
std::atomic<bool> warned_memory{false};

void WarnOnce(std::atomic<bool>& warned, const char* what, int error, const char* hint) {
  if (warned.exchange(true)) return;
  std::fprintf(stderr, "surefootd: warning: %s refused (%s); running on without it. %s\n", what,
               std::strerror(error), hint);
}

}  // namespace

void ValidateThreadConfig(const ThreadConfig& config, std::string_view field) {
  if (config.priority < 0 || config.priority > 99) {
    throw std::invalid_argument(std::string(field) + ".priority = " +
                                std::to_string(config.priority) +
                                " is out of range: 0 (ordinary scheduling) or 1..99 (SCHED_FIFO)");
  }
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (config.cpu < -1 || config.cpu >= cpus) {
    throw std::invalid_argument(std::string(field) + ".cpu = " + std::to_string(config.cpu) +
                                " is not a CPU of this machine: -1 (not pinned) or 0.." +
                                std::to_string(cpus - 1));
  }
}

std::string_view ToString(RtSetting setting) {
  switch (setting) {
    case RtSetting::kNotRequested: return "not requested";
    case RtSetting::kApplied: return "applied";
    case RtSetting::kRefused: return "refused";
  }
  return "unknown";
}

ThreadSetup ApplyThreadConfig(const ThreadConfig& config, std::string_view thread_name) noexcept {
  ThreadSetup setup;
  if (!thread_name.empty()) {
    char name[16] = {};  // the kernel keeps 15 characters
    std::memcpy(name, thread_name.data(), std::min<std::size_t>(thread_name.size(), 15));
    pthread_setname_np(pthread_self(), name);
  }
  if (config.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(config.cpu), &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    setup.affinity = error == 0 ? RtSetting::kApplied : RtSetting::kRefused;
    if (error != 0) {
      WarnOnce(warned_affinity, "CPU affinity", error, "Threads are not pinned to their CPUs.");
    }
  }
  if (config.priority > 0) {
    sched_param param{};
    param.sched_priority = config.priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    setup.scheduling = error == 0 ? RtSetting::kApplied : RtSetting::kRefused;
    if (error != 0) {
      WarnOnce(warned_scheduling, "SCHED_FIFO", error,
               "Loops run with ordinary scheduling and more jitter; grant CAP_SYS_NICE or "
               "LimitRTPRIO (systemd/surefootd.service).");
    }
  }
  return setup;
}

RtSetting LockMemory() noexcept {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return RtSetting::kApplied;
  WarnOnce(warned_memory, "mlockall", errno,
           "Page faults may stall the rt loop; grant CAP_IPC_LOCK or LimitMEMLOCK=infinity "
           "(systemd/surefootd.service).");
  return RtSetting::kRefused;
}

// noinline so that the array really is on this frame's stack, below the caller's.
[[gnu::noinline]] void PrefaultStack(std::size_t bytes) noexcept {
  if (bytes > kMaxStackPrefault) std::abort();
  volatile unsigned char stack[kMaxStackPrefault];
  for (std::size_t i = 0; i < bytes; i += 4096) stack[kMaxStackPrefault - 1 - i] = 0;
  static_cast<void>(stack[kMaxStackPrefault - 1]);  // a read, so the writes count as used
}

RtThread::RtThread(std::string name, const ThreadConfig& config, std::size_t stack_prefault_bytes,
                   std::function<void()> body) {
  std::promise<ThreadSetup> applied;
  std::future<ThreadSetup> setup = applied.get_future();
  thread_ = std::thread([name = std::move(name), config, stack_prefault_bytes,
                         body = std::move(body), applied = std::move(applied)]() mutable {
    applied.set_value(ApplyThreadConfig(config, name));
    PrefaultStack(stack_prefault_bytes);
    body();
  });
  setup_ = setup.get();
}

RtThread::~RtThread() { Join(); }

void RtThread::Join() {
  if (thread_.joinable()) thread_.join();
}

std::chrono::nanoseconds MonotonicNow() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

DeadlineStep NextDeadline(std::chrono::nanoseconds deadline, std::chrono::nanoseconds now,
                          std::chrono::nanoseconds period) noexcept {
  DeadlineStep step{deadline + period, 0};
  if (now >= step.next) {
    step.missed = static_cast<std::uint64_t>((now - step.next) / period) + 1;
    step.next += period * static_cast<std::int64_t>(step.missed);
  }
  return step;
}

PeriodicTimer::PeriodicTimer(std::chrono::nanoseconds period) {
  if (period <= std::chrono::nanoseconds::zero()) std::abort();
  stats_.period = period;
}

void PeriodicTimer::Start() noexcept {
  deadline_ = MonotonicNow();  // the first wait goes to one period from now
  in_cycle_ = false;
}

std::chrono::nanoseconds PeriodicTimer::WaitForNextCycle() noexcept {
  const std::chrono::nanoseconds now = MonotonicNow();
  DeadlineStep step{deadline_ + stats_.period, 0};
  if (in_cycle_) {
    stats_.cycle_time.Record(now - woke_);
    ++stats_.cycles;
    step = NextDeadline(deadline_, now, stats_.period);
    stats_.deadline_misses += step.missed;
  }
  deadline_ = step.next;
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(deadline_);
  const timespec wake{static_cast<time_t>(seconds.count()),
                      static_cast<long>((deadline_ - seconds).count())};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
  }
  woke_ = MonotonicNow();
  stats_.period_error.Record(woke_ - deadline_);
  in_cycle_ = true;
  return deadline_;
}

}  // namespace surefoot::daemon
