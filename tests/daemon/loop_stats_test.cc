#include "daemon/loop_stats.h"

#include <gtest/gtest.h>

#include <chrono>

namespace surefoot::daemon {
namespace {

using std::chrono::microseconds;
using std::chrono::nanoseconds;
using std::chrono::seconds;

TEST(DurationHistogramTest, EmptyHistogramReportsZero) {
  DurationHistogram histogram;
  EXPECT_EQ(histogram.count(), 0u);
  EXPECT_EQ(histogram.Percentile(0.5), nanoseconds(0));
  EXPECT_EQ(histogram.max(), nanoseconds(0));
}

TEST(DurationHistogramTest, PercentilesOfAUniformSpreadAreWithinTheBucketResolution) {
  DurationHistogram histogram;
  for (int us = 1; us <= 1000; ++us) histogram.Record(microseconds(us));
  EXPECT_EQ(histogram.count(), 1000u);
  EXPECT_EQ(histogram.max(), microseconds(1000));
  // Upper estimates, at most one bucket (1/32 of the value) above the true quantile.
  const double p50 = static_cast<double>(histogram.Percentile(0.50).count());
  const double p99 = static_cast<double>(histogram.Percentile(0.99).count());
  EXPECT_GE(p50, 500e3);
  EXPECT_LE(p50, 500e3 * (1.0 + 1.0 / 32));
  EXPECT_GE(p99, 990e3);
  EXPECT_LE(p99, 990e3 * (1.0 + 1.0 / 32));
  EXPECT_EQ(histogram.Percentile(1.0), microseconds(1000));
}

TEST(DurationHistogramTest, SmallDurationsAreExact) {
  DurationHistogram histogram;
  for (int ns = 0; ns < 32; ++ns) histogram.Record(nanoseconds(ns));
  EXPECT_EQ(histogram.Percentile(0.5), nanoseconds(15));
  EXPECT_EQ(histogram.Percentile(0.0), nanoseconds(0));
}

TEST(DurationHistogramTest, NegativeDurationsCountAsZero) {
  DurationHistogram histogram;
  histogram.Record(nanoseconds(-5));
  EXPECT_EQ(histogram.count(), 1u);
  EXPECT_EQ(histogram.max(), nanoseconds(0));
  EXPECT_EQ(histogram.Percentile(0.99), nanoseconds(0));
}

TEST(DurationHistogramTest, DurationsBeyondTheRangeKeepAnExactMax) {
  DurationHistogram histogram;
  histogram.Record(seconds(100));  // beyond 2^36 ns: counted in the last bucket
  EXPECT_EQ(histogram.max(), seconds(100));
  EXPECT_GT(histogram.Percentile(0.5), seconds(60));
  EXPECT_LE(histogram.Percentile(0.5), seconds(100));
}

TEST(LoopStatsTest, SummarizeReportsBothHistogramsAndTheCounters) {
  LoopStats stats;
  stats.period = microseconds(4000);
  stats.cycles = 3;
  stats.deadline_misses = 1;
  stats.cycle_time.Record(microseconds(100));
  stats.period_error.Record(microseconds(20));
  const LoopTiming timing = stats.Summarize();
  EXPECT_EQ(timing.period, microseconds(4000));
  EXPECT_EQ(timing.cycles, 3u);
  EXPECT_EQ(timing.deadline_misses, 1u);
  EXPECT_EQ(timing.cycle_time.max, microseconds(100));
  EXPECT_EQ(timing.period_error.p99, microseconds(20));
}

}  // namespace
}  // namespace surefoot::daemon
