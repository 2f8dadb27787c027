// Elevation maps into a real surefootd (--hal sim) over loopback DDS, from a separate DDS
// participant (test_operator.h): with --map-source dds the daemon takes the good maps and refuses
// the bad ones (a late duplicate of the last map taken, wrong size, a NaN variance under a known
// height, a stale stamp, another frame, an absurd resolution), says why once per reason on stderr,
// and reports what it did in Telemetry.maps; it keeps running throughout. With the default
// --map-source sim, the simulated world's ray caster feeds the controller once it stands (and has
// an estimate to register the maps with).

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/testing/child_process.h"
#include "tests/dds/dds_test_env.h"
#include "tests/dds/surefootd_harness.h"
#include "tests/dds/test_operator.h"

namespace surefoot {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::ChildProcess;
using testing::ChildResult;
using testing::Contains;

const std::string kSurefootd = SUREFOOTD;
const std::string kSurefootctl = SUREFOOTCTL;

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A flat 40 x 30 map of 2 cm cells at height 0 (variance 1e-5 m^2) in frame "odom", stamped now.
struct MapSample {
  std::vector<float> heights = std::vector<float>(40 * 30, 0.0F);
  std::vector<float> variances = std::vector<float>(40 * 30, 1e-5F);
  surefoot_ElevationMap sample{};
  explicit MapSample(std::uint64_t sequence) {
    sample.stamp_ns = WallNs();
    sample.sequence_number = sequence;
    std::snprintf(sample.frame, sizeof sample.frame, "%s", "odom");
    sample.resolution = 0.02;
    sample.origin_W[0] = -0.4;
    sample.origin_W[1] = -0.3;
    sample.rows = 40;
    sample.cols = 30;
  }
  const surefoot_ElevationMap& Get() {
    sample.heights = {static_cast<std::uint32_t>(heights.size()),
                      static_cast<std::uint32_t>(heights.size()), heights.data(), false};
    sample.variances = {static_cast<std::uint32_t>(variances.size()),
                        static_cast<std::uint32_t>(variances.size()), variances.data(), false};
    return sample;
  }
};

class SurefootdMapTest : public ::testing::Test {
 protected:
  void Start(const std::vector<std::string>& extra) {
    robot_ = dds::testing::UniqueRobotName("surefootd-map");
    segment_ = "/surefoot-test-map-" + std::to_string(getpid()) + "-" + std::to_string(++starts_);
    std::vector<std::string> args = testing::SurefootdSimArgs(kSurefootd, robot_, segment_);
    args.insert(args.end(), extra.begin(), extra.end());
    daemon_ = std::make_unique<ChildProcess>(args);
    op_ = std::make_unique<dds::testing::TestOperator>(DDS_DOMAIN_DEFAULT, robot_);
    ASSERT_TRUE(op_->Connect(seconds(10))) << "surefootd did not answer:\n" << Log();
  }

  void TearDown() override {
    op_.reset();
    if (!daemon_) return;
    daemon_->Signal(SIGTERM);
    const ChildResult result = daemon_->Wait(seconds(8));
    EXPECT_EQ(result.exit_code, 0) << result.err;
  }

  std::string Log() { return daemon_ ? daemon_->Peek().err : ""; }

  // Waits for telemetry whose map counters satisfy `done`.
  template <typename Done>
  std::optional<surefoot_Telemetry> MapsReach(Done done,
                                              std::chrono::nanoseconds timeout = seconds(5)) {
    return op_->WaitForTelemetry([&](const surefoot_Telemetry& t) { return done(t.maps); },
                                 timeout);
  }

  std::string robot_;
  std::string segment_;
  int starts_ = 0;
  std::unique_ptr<ChildProcess> daemon_;
  std::unique_ptr<dds::testing::TestOperator> op_;
};

TEST_F(SurefootdMapTest, TakesTheGoodMapsAndRefusesTheBadOnes) {
  Start({"--map-source", "dds"});
  ASSERT_TRUE(op_->maps.WaitForReaders(1, seconds(5))) << Log();

  MapSample good(1);
  ASSERT_EQ(op_->maps.Write(good.Get()), DDS_RETCODE_OK);
  auto t = MapsReach([](const surefoot_MapIntakeStatus& m) { return m.accepted == 1; });
  ASSERT_TRUE(t) << Log();
  EXPECT_EQ(t->maps.last_accepted_sequence, 1u);
  EXPECT_EQ(t->maps.published, 1u);
  EXPECT_EQ(t->maps.refused, 0u);

  // A map stamped as the last one taken (a late duplicate): out of order.
  MapSample late(2);
  late.sample.stamp_ns = good.sample.stamp_ns;
  ASSERT_EQ(op_->maps.Write(late.Get()), DDS_RETCODE_OK);
  t = MapsReach([](const surefoot_MapIntakeStatus& m) { return m.refused == 1; });
  ASSERT_TRUE(t) << Log();
  EXPECT_EQ(t->maps.last_refusal, surefoot_MAP_OUT_OF_ORDER);

  // Each bad map, one at a time, and the reason the daemon gives for it.
  struct Bad {
    std::uint64_t sequence;
    void (*spoil)(MapSample*);
    surefoot_MapRefusal reason;
    const char* logged;
  };
  const std::vector<Bad> bad = {
      {2, [](MapSample* m) { m->heights.resize(100); }, surefoot_MAP_BAD_SIZE,
       "refused (bad size)"},
      {3, [](MapSample* m) { m->variances[17] = std::numeric_limits<float>::quiet_NaN(); },
       surefoot_MAP_BAD_VARIANCE, "refused (bad variance): elevation map #3: variances[17] = nan"},
      {4, [](MapSample* m) { m->sample.stamp_ns -= 5'000'000'000; }, surefoot_MAP_STALE,
       "refused (stale)"},
      {5, [](MapSample* m) { std::snprintf(m->sample.frame, sizeof m->sample.frame, "%s", "map"); },
       surefoot_MAP_WRONG_FRAME, "frame = 'map' is not the controller's frame 'odom'"},
      {6, [](MapSample* m) { m->sample.resolution = 1e9; }, surefoot_MAP_BAD_RESOLUTION,
       "resolution = 1e+09 m is out of range: [0.005, 0.2] m"},
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    MapSample m(bad[k].sequence);
    bad[k].spoil(&m);
    ASSERT_EQ(op_->maps.Write(m.Get()), DDS_RETCODE_OK);
    t = MapsReach([&](const surefoot_MapIntakeStatus& s) { return s.refused == k + 2; });
    ASSERT_TRUE(t) << "map #" << bad[k].sequence << "\n" << Log();
    EXPECT_EQ(t->maps.last_refusal, bad[k].reason) << "map #" << bad[k].sequence;
    EXPECT_EQ(t->maps.accepted, 1u);
    EXPECT_EQ(t->maps.last_accepted_sequence, 1u);
  }
  // A second bad map of a reason already given is counted, not logged again.
  MapSample again(8);
  again.sample.resolution = 0.0;
  ASSERT_EQ(op_->maps.Write(again.Get()), DDS_RETCODE_OK);
  ASSERT_TRUE(MapsReach([](const surefoot_MapIntakeStatus& s) { return s.refused == 7; })) << Log();
  EXPECT_TRUE(Contains(Log(), "refused (out of order)")) << Log();

  MapSample later(9);
  ASSERT_EQ(op_->maps.Write(later.Get()), DDS_RETCODE_OK);
  t = MapsReach([](const surefoot_MapIntakeStatus& m) { return m.accepted == 2; });
  ASSERT_TRUE(t) << Log();
  EXPECT_EQ(t->maps.received, 9u);
  EXPECT_EQ(t->maps.last_accepted_sequence, 9u);
  EXPECT_EQ(t->maps.published, 2u);

  const std::string log = Log();
  for (const Bad& b : bad) EXPECT_TRUE(Contains(log, b.logged)) << b.logged << "\n" << log;
  std::size_t resolution_lines = 0;
  for (std::size_t at = log.find("refused (bad resolution)"); at != std::string::npos;
       at = log.find("refused (bad resolution)", at + 1)) {
    ++resolution_lines;
  }
  EXPECT_EQ(resolution_lines, 1u) << log;
  // Still running: TearDown's SIGTERM ends it with 0.
}

TEST_F(SurefootdMapTest, TheSimulatedWorldFeedsMapsOnceTheRobotStands) {
  Start({});  // --map-source sim, the --hal sim default
  std::this_thread::sleep_for(milliseconds(500));
  auto t = MapsReach([](const surefoot_MapIntakeStatus&) { return true; });
  ASSERT_TRUE(t);
  EXPECT_EQ(t->maps.published, 0u);  // damped: no estimate to register a map with
  EXPECT_EQ(t->maps.received, 0u);   // and no DDS intake
  ASSERT_TRUE(op_->Send(surefoot_CMD_STAND).value_or(surefoot_Reply{}).accepted);
  // Standing on the WBC with an estimate: 10 maps a second.
  t = MapsReach([](const surefoot_MapIntakeStatus& m) { return m.published >= 5; }, seconds(15));
  ASSERT_TRUE(t) << Log();
  EXPECT_TRUE(Contains(Log(), "elevation maps from the simulated world's ray caster")) << Log();
}

}  // namespace
}  // namespace surefoot
