// The elevation-map intake (daemon/map_intake.h): a good map is handed on in the controller's
// clock with its variances; every bad input (size, resolution, origin, height, variance, frame,
// stale, future, out of order) is refused with a reason and a message naming the field, the
// value and the allowed range, counted, and logged once per reason.

#include "daemon/map_intake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/async_log.h"

namespace surefoot::daemon {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;  // wall clock, ns
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A valid 3 x 4 map stamped 20 ms before kNow, its data owned here.
struct Fixture {
  std::vector<float> heights = std::vector<float>(12, 0.05F);
  std::vector<float> variances = std::vector<float>(12, 1e-5F);
  MapMessage map;
  Fixture() {
    heights[7] = kNaN;  // unknown
    variances[7] = kNaN;
    map.stamp_ns = kNow - 20'000'000;
    map.sequence_number = 4;
    map.frame = "odom";
    map.resolution = 0.02;
    map.origin_W = {1.0, -0.5};
    map.rows = 3;
    map.cols = 4;
    Point();
  }
  void Point() {
    map.heights = heights.data();
    map.num_heights = heights.size();
    map.variances = variances.data();
    map.num_variances = variances.size();
  }
};

MapVerdict Check(const MapMessage& map, std::optional<std::int64_t> last = std::nullopt) {
  return CheckMapMessage(map, config::TerrainMapConfig{}, kNow, last);
}

TEST(MapIntake, AGoodMapPasses) {
  const Fixture f;
  const MapVerdict v = Check(f.map);
  EXPECT_EQ(v.reason, MapRefusal::kAccepted);
  EXPECT_EQ(v.text, "");
}

TEST(MapIntake, EachBadFieldIsRefusedWithItsReasonAndRange) {
  struct Case {
    std::function<void(Fixture*)> spoil;
    MapRefusal reason;
    std::string text;
  };
  const std::vector<Case> cases = {
      {[](Fixture* f) { f->map.rows = 0; }, MapRefusal::kBadSize,
       "elevation map #4: rows x cols = 0 x 4 is out of range: 1 to 65536 cells"},
      {[](Fixture* f) { f->map.rows = 300, f->map.cols = 300; }, MapRefusal::kBadSize,
       "elevation map #4: rows x cols = 300 x 300 is out of range: 1 to 65536 cells"},
      {[](Fixture* f) { f->variances.resize(11); }, MapRefusal::kBadSize,
       "elevation map #4: heights has 12 values and variances 11, rows x cols = 3 x 4 needs 12 "
       "each"},
      {[](Fixture* f) { f->map.resolution = 5.0; }, MapRefusal::kBadResolution,
       "elevation map #4: resolution = 5 m is out of range: [0.005, 0.2] m"},
      {[](Fixture* f) { f->map.resolution = std::nan(""); }, MapRefusal::kBadResolution,
       "elevation map #4: resolution = nan m is out of range: [0.005, 0.2] m"},
      {[](Fixture* f) { f->map.origin_W[1] = std::numeric_limits<double>::infinity(); },
       MapRefusal::kBadOrigin, "elevation map #4: origin_W[1] = inf is not a finite number"},
      {[](Fixture* f) { f->map.frame = "map"; }, MapRefusal::kWrongFrame,
       "elevation map #4: frame = 'map' is not the controller's frame 'odom'"},
      {[](Fixture* f) { f->heights[2] = std::numeric_limits<float>::infinity(); },
       MapRefusal::kBadHeight,
       "elevation map #4: heights[2] = inf m is out of range: NaN (unknown) or within +-100 m"},
      {[](Fixture* f) { f->heights[2] = 1e6F; }, MapRefusal::kBadHeight,
       "elevation map #4: heights[2] = 1000000 m is out of range: NaN (unknown) or within +-100 m"},
      {[](Fixture* f) { f->variances[3] = kNaN; }, MapRefusal::kBadVariance,
       "elevation map #4: variances[3] = nan m^2 for the known height 0.0500000007 m: a known "
       "height needs a finite variance >= 0"},
      {[](Fixture* f) { f->variances[3] = -1e-4F; }, MapRefusal::kBadVariance,
       "elevation map #4: variances[3] = -9.99999975e-05 m^2 for the known height 0.0500000007 "
       "m: a known height needs a finite variance >= 0"},
      {[](Fixture* f) { f->map.stamp_ns = kNow - 600'000'000; }, MapRefusal::kStale,
       "elevation map #4: stamp_ns = 1699999999400000000 is 0.6 s old: at most 0.5 s"},
      {[](Fixture* f) { f->map.stamp_ns = std::numeric_limits<std::int64_t>::min(); },
       MapRefusal::kStale,
       "elevation map #4: stamp_ns = -9223372036854775808 is 1.0923372e+10 s old: at most 0.5 s"},
      {[](Fixture* f) { f->map.stamp_ns = kNow + 200'000'000; }, MapRefusal::kFuture,
       "elevation map #4: stamp_ns = 1700000000200000000 is 0.2 s ahead of the daemon's clock: at "
       "most 0.1 s"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    Fixture f;
    cases[k].spoil(&f);
    f.Point();
    const MapVerdict v = Check(f.map);
    EXPECT_EQ(v.reason, cases[k].reason) << "case " << k << ": " << v.text;
    EXPECT_EQ(v.text, cases[k].text) << "case " << k;
  }
}

TEST(MapIntake, AMapNotAfterTheLastTakenIsOutOfOrder) {
  const Fixture f;
  EXPECT_EQ(Check(f.map, f.map.stamp_ns).reason, MapRefusal::kOutOfOrder);
  EXPECT_EQ(Check(f.map, f.map.stamp_ns - 1).reason, MapRefusal::kAccepted);
}

TEST(MapIntake, TakesGoodMapsInTheControllersClockAndCountsTheBadOnes) {
  auto sink = std::make_unique<MapSource>();
  std::int64_t wall = kNow;
  MapIntake intake(
      config::TerrainMapConfig{}, *sink,
      [] { return std::chrono::nanoseconds(std::chrono::seconds(42)); },
      /*log=*/false, [&] { return wall; });
  Fixture f;
  ASSERT_TRUE(intake.Take(f.map));
  const terrain::ElevationMap* map = sink->Latest();
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(map->frame_name(), "odom");
  EXPECT_EQ(map->sequence, 4u);
  EXPECT_EQ(map->stamp, std::chrono::seconds(42) - std::chrono::milliseconds(20));
  EXPECT_EQ(map->rows, 3);
  EXPECT_EQ(map->cols, 4);
  EXPECT_EQ(map->origin_x, 1.0);
  EXPECT_EQ(map->resolution, 0.02);
  EXPECT_EQ(map->heights[0], 0.05F);
  EXPECT_TRUE(std::isnan(map->heights[7]));
  EXPECT_EQ(map->variances[0], 1e-5F);

  EXPECT_FALSE(intake.Take(f.map));  // the same map again: not after the last
  Fixture wrong;
  wrong.map.frame = "base";
  wrong.map.stamp_ns += 1;
  EXPECT_FALSE(intake.Take(wrong.map));
  wall += 1'000'000'000;  // the fixture's stamp is now a second old
  Fixture later;
  later.map.sequence_number = 5;
  EXPECT_FALSE(intake.Take(later.map));
  later.map.stamp_ns = wall;
  EXPECT_TRUE(intake.Take(later.map));

  const MapIntakeStats s = intake.stats();
  EXPECT_EQ(s.received, 5u);
  EXPECT_EQ(s.accepted, 2u);
  EXPECT_EQ(s.refused, 3u);
  EXPECT_EQ(s.last_accepted_sequence, 5u);
  EXPECT_EQ(s.last_refusal, MapRefusal::kStale);
  EXPECT_EQ(s.refused_by_reason[static_cast<std::size_t>(MapRefusal::kOutOfOrder)], 1u);
  EXPECT_EQ(s.refused_by_reason[static_cast<std::size_t>(MapRefusal::kWrongFrame)], 1u);
  EXPECT_EQ(s.refused_by_reason[static_cast<std::size_t>(MapRefusal::kStale)], 1u);
  EXPECT_EQ(sink->published(), 2u);
  const terrain::ElevationMap* latest = sink->Latest();
  ASSERT_NE(latest, nullptr);
  EXPECT_EQ(latest->sequence, 5u);
}

TEST(MapIntake, LogsEachReasonOnce) {
  auto sink = std::make_unique<MapSource>();
  MapIntake intake(
      config::TerrainMapConfig{}, *sink, [] { return std::chrono::nanoseconds(0); },
      /*log=*/true, [] { return kNow; });
  Fixture f;
  f.map.frame = "map";
  ::testing::internal::CaptureStderr();
  for (int k = 0; k < 20; ++k) intake.Take(f.map);
  f.map.frame = "odom";
  f.map.resolution = 0.0;
  for (int k = 0; k < 20; ++k) intake.Take(f.map);
  ASSERT_TRUE(AsyncLog::Instance().Flush(2000));  // the lines go through the daemon's log thread
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2) << log;
  EXPECT_NE(log.find("refused (wrong frame): elevation map #4: frame = 'map'"), std::string::npos)
      << log;
  EXPECT_NE(log.find("refused (bad resolution)"), std::string::npos) << log;
  EXPECT_EQ(intake.stats().refused, 40u);
}

}  // namespace
}  // namespace surefoot::daemon
