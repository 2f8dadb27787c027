#include "daemon/loop_stats.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace surefoot::daemon {

int DurationHistogram::BucketOf(std::uint64_t value) noexcept {
  constexpr std::uint64_t kLargest = (std::uint64_t{1} << kMaxBits) - 1;
  value = std::min(value, kLargest);
  if (value < (std::uint64_t{1} << kSubBits)) return static_cast<int>(value);
  const int exponent = static_cast<int>(std::bit_width(value)) - 1;  // >= kSubBits
  const int shift = exponent - kSubBits;
  const auto sub = static_cast<int>(value >> shift) - (1 << kSubBits);
  return ((exponent - kSubBits + 1) << kSubBits) + sub;
}

std::uint64_t DurationHistogram::UpperEdge(int bucket) noexcept {
  const int block = bucket >> kSubBits;
  const int sub = bucket & ((1 << kSubBits) - 1);
  if (block == 0) return static_cast<std::uint64_t>(sub);
  const int shift = block - 1;
  const std::uint64_t lower = static_cast<std::uint64_t>((1 << kSubBits) + sub) << shift;
  return lower + (std::uint64_t{1} << shift) - 1;
}

void DurationHistogram::Record(std::chrono::nanoseconds duration) noexcept {
  const std::uint64_t value = duration.count() > 0 ? static_cast<std::uint64_t>(duration.count()) : 0;
  ++counts_[static_cast<std::size_t>(BucketOf(value))];
  ++count_;
  max_ = std::max(max_, value);
}

std::chrono::nanoseconds DurationHistogram::Percentile(double q) const noexcept {
  if (count_ == 0) return std::chrono::nanoseconds(0);
  q = std::clamp(q, 0.0, 1.0);
  // The rank of the q-quantile among count_ samples, 1-based.
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int bucket = 0; bucket < kBuckets; ++bucket) {
    seen += counts_[static_cast<std::size_t>(bucket)];
    if (seen >= rank) {
      return std::chrono::nanoseconds(static_cast<std::int64_t>(std::min(UpperEdge(bucket), max_)));
    }
  }
  return max();
}

DurationSummary Summarize(const DurationHistogram& histogram) noexcept {
  return {histogram.Percentile(0.50), histogram.Percentile(0.99), histogram.max()};
}

LoopTiming LoopStats::Summarize() const noexcept {
  return {period, cycles, deadline_misses, daemon::Summarize(cycle_time),
          daemon::Summarize(period_error)};
}

}  // namespace surefoot::daemon
