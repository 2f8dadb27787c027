#pragma once
/// @file
/// Per-loop timing statistics that allocate nothing: a fixed-size log-linear histogram of durations
/// with percentile estimates, and the counters of one periodic loop.

#include <array>
#include <chrono>
#include <cstdint>

namespace surefoot::daemon {

/// Histogram of durations with fixed buckets (as in HdrHistogram): exact below 32 ns, then 32
/// buckets per power of two (each bucket at most 1/32 = 3.1 % of its value wide), up to 2^36 ns
/// (about 69 s); longer durations count in the last bucket. The exact maximum is kept aside.
/// A value (copyable, 8 KiB). `Record` is O(1) and real-time; `Percentile` scans the buckets.
class DurationHistogram {
 public:
  /// Counts one duration; negative durations count as zero.
  void Record(std::chrono::nanoseconds duration) noexcept;

  std::uint64_t count() const noexcept { return count_; }
  /// The largest duration recorded (exact), 0 if none.
  std::chrono::nanoseconds max() const noexcept { return std::chrono::nanoseconds(max_); }
  /// An upper estimate of the q-quantile, q in [0, 1]: the upper edge of the bucket holding it
  /// (never above max()). 0 if nothing was recorded.
  std::chrono::nanoseconds Percentile(double q) const noexcept;

 private:
  static constexpr int kSubBits = 5;
  static constexpr int kMaxBits = 36;
  static constexpr int kBuckets = (kMaxBits - kSubBits + 1) << kSubBits;  // 1024

  static int BucketOf(std::uint64_t value) noexcept;
  static std::uint64_t UpperEdge(int bucket) noexcept;

  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t max_ = 0;
};

/// p50, p99 and max of one histogram: a value.
struct DurationSummary {
  std::chrono::nanoseconds p50{0};
  std::chrono::nanoseconds p99{0};
  std::chrono::nanoseconds max{0};
};

DurationSummary Summarize(const DurationHistogram& histogram) noexcept;

/// Timing of a periodic loop as published (to the state segment, STATUS lines): a value,
/// trivially copyable.
struct LoopTiming {
  std::chrono::nanoseconds period{0};  ///< nominal period
  std::uint64_t cycles = 0;            ///< cycles completed
  std::uint64_t deadline_misses = 0;   ///< deadlines passed before the cycle's work ended
  DurationSummary cycle_time;          ///< wake-up to end of the cycle's work
  DurationSummary period_error;        ///< wake-up lateness past the deadline
};

/// The statistics a periodic loop keeps: a plain value, owned by the loop's thread.
struct LoopStats {
  std::chrono::nanoseconds period{0};
  std::uint64_t cycles = 0;
  std::uint64_t deadline_misses = 0;
  DurationHistogram cycle_time;
  DurationHistogram period_error;

  LoopTiming Summarize() const noexcept;
};

}  // namespace surefoot::daemon
