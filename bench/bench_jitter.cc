// The loop-jitter probe: runs the daemon's periodic timer (daemon/rt_thread.h: absolute
// CLOCK_MONOTONIC deadlines, SCHED_FIFO, pinned, memory locked) at 250 Hz and reports the
// period error (wake-up lateness) p50, p99 and max, the cycle time and the deadline misses,
// without and with a CPU hog (a memory-streaming busy loop) on the other core.
//
//   bench_jitter [--seconds S] [--hog off|other|same|both] [--rate HZ] [--priority P]
//                [--cpu C] [--work-us W]
//
// Defaults: 60 s per run, --hog both (a run without the hog, then one with it on the other
// core), 250 Hz, SCHED_FIFO priority 80 on CPU 1, no work in the cycle. "same" puts the hog on
// the loop's own CPU (SCHED_FIFO must then preempt it).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "daemon/rt_thread.h"

namespace {

using surefoot::daemon::LoopTiming;
using surefoot::daemon::PeriodicTimer;
using surefoot::daemon::RtSetting;
using surefoot::daemon::RtThread;
using surefoot::daemon::ThreadConfig;

struct Options {
  double seconds = 60.0;
  std::string hog = "both";
  double rate_hz = 250.0;
  ThreadConfig rt{80, 1};
  double work_us = 0.0;
};

[[noreturn]] void Usage(const char* message) {
  std::fprintf(stderr,
               "bench_jitter: %s\nusage: bench_jitter [--seconds S] [--hog off|other|same|both] "
               "[--rate HZ] [--priority P] [--cpu C] [--work-us W]\n",
               message);
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage(("missing value after " + flag).c_str());
    const char* value = argv[++i];
    char* end = nullptr;
    const double number = std::strtod(value, &end);
    const bool numeric = end != value && *end == '\0';
    if (flag == "--hog") {
      options.hog = value;
      if (options.hog != "off" && options.hog != "other" && options.hog != "same" &&
          options.hog != "both") {
        Usage("--hog takes off, other, same or both");
      }
    } else if (!numeric) {
      Usage((flag + " takes a number, not \"" + value + "\"").c_str());
    } else if (flag == "--seconds" && number > 0) {
      options.seconds = number;
    } else if (flag == "--rate" && number > 0 && number <= 10000) {
      options.rate_hz = number;
    } else if (flag == "--priority") {
      options.rt.priority = static_cast<int>(number);
    } else if (flag == "--cpu") {
      options.rt.cpu = static_cast<int>(number);
    } else if (flag == "--work-us" && number >= 0) {
      options.work_us = number;
    } else {
      Usage(("unknown flag or value out of range: " + flag + " " + value).c_str());
    }
  }
  try {
    surefoot::daemon::ValidateThreadConfig(options.rt, "--priority/--cpu");
  } catch (const std::invalid_argument& error) {
    Usage(error.what());
  }
  return options;
}

// Streams through 32 MiB so that the hog also loads the memory bus and the shared cache.
void Hog(const std::atomic<bool>& stop) {
  std::vector<unsigned char> buffer(32u << 20);
  unsigned char value = 0;
  while (!stop.load(std::memory_order_relaxed)) std::memset(buffer.data(), ++value, buffer.size());
}

void BusyFor(std::chrono::nanoseconds duration) {
  const auto end = surefoot::daemon::MonotonicNow() + duration;
  while (surefoot::daemon::MonotonicNow() < end) {
  }
}

double Us(std::chrono::nanoseconds duration) {
  return std::chrono::duration<double, std::micro>(duration).count();
}

void Run(const Options& options, const char* hog) {
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  const int rt_cpu = options.rt.cpu >= 0 ? options.rt.cpu : 0;
  const int hog_cpu = std::string(hog) == "same" ? rt_cpu : static_cast<int>((rt_cpu + 1) % cpus);
  std::atomic<bool> stop{false};
  RtThread hog_thread;
  if (std::string(hog) != "off") {
    hog_thread = RtThread("hog", {0, hog_cpu}, 0, [&stop] { Hog(stop); });
  }
  LoopTiming timing;
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / options.rate_hz));
  const auto cycles = static_cast<long>(options.seconds * options.rate_hz);
  const auto work = std::chrono::nanoseconds(std::llround(options.work_us * 1e3));
  RtSetting scheduling = RtSetting::kNotRequested;
  {
    RtThread loop("jitter", options.rt, 256 * 1024, [&] {
      PeriodicTimer timer(period);
      timer.Start();
      for (long i = 0; i <= cycles; ++i) {
        timer.WaitForNextCycle();
        BusyFor(work);
      }
      timing = timer.stats().Summarize();
    });
    scheduling = loop.setup().scheduling;
  }
  stop = true;
  hog_thread.Join();
  std::string hog_text = std::string(hog) == "off" ? "no hog"
                         : std::string("hog on cpu ") + std::to_string(hog_cpu);
  std::printf(
      "jitter %.0f Hz %.0f s, %s, loop on cpu %d, SCHED_FIFO %d %s: period error p50 %.1f us, "
      "p99 %.1f us, max %.1f us; cycle time p50 %.1f us, p99 %.1f us, max %.1f us; deadline "
      "misses %llu of %llu cycles\n",
      options.rate_hz, options.seconds, hog_text.c_str(), options.rt.cpu, options.rt.priority,
      std::string(surefoot::daemon::ToString(scheduling)).c_str(), Us(timing.period_error.p50),
      Us(timing.period_error.p99), Us(timing.period_error.max), Us(timing.cycle_time.p50),
      Us(timing.cycle_time.p99), Us(timing.cycle_time.max),
      static_cast<unsigned long long>(timing.deadline_misses),
      static_cast<unsigned long long>(timing.cycles));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = Parse(argc, argv);
  const RtSetting locked = surefoot::daemon::LockMemory();
  std::printf("bench_jitter: mlockall %s\n", std::string(surefoot::daemon::ToString(locked)).c_str());
  if (options.hog == "both") {
    Run(options, "off");
    Run(options, "other");
  } else {
    Run(options, options.hog.c_str());
  }
  return 0;
}
