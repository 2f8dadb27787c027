// The VFA as SEND calls it (daemon/foothold_adapter.h): settings from the shipped configuration
// and the URDF; blind walks, no map and a map too old leave the references and the whole plane,
// said once per change; a map-aided walk on a map with a hole moves the foothold out of it and
// its touch-down target gets the region's half-spaces; once its status holds, Adapt allocates
// nothing (tests/testing/counting_new.h).

#include "daemon/foothold_adapter.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "tests/terrain/synthetic_maps.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"
#include "tests/testing/counting_new.h"

namespace surefoot::daemon {
namespace {

using surefoot::testing::Aliengo;
const config::ControllerConfig& Shipped() { return surefoot::testing::ShippedControllerConfig(); }

// Publishes a map with an 8 cm gap at x in (0.51, 0.59) (planks 12 cm high) stamped at 10 s.
void PublishGapMap(MapSource* maps) {
  const auto made =
      terrain::testing::MakeMap([](double x, double) { return x > 0.51 && x < 0.59 ? 0.0 : 0.12; });
  maps->BeginWrite() = *made;
  maps->Publish();
}

TEST(FootholdAdapter, SettingsComeFromTheConfigurationAndTheUrdf) {
  const terrain::VfaSettings s = MakeVfaSettings(Shipped(), Aliengo());
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.window_cells, 15);
  EXPECT_EQ(s.max_map_age_s, Shipped().terrain.map.max_age_s);
  EXPECT_EQ(s.max_leg_extension_m, Shipped().probing.max_leg_extension_m);
  EXPECT_EQ(s.step_height_m, Shipped().gait.step_height_m);
  EXPECT_DOUBLE_EQ(s.foot_radius_m, 0.0265);
  EXPECT_DOUBLE_EQ(s.legs[0].thigh_length, 0.25);
  EXPECT_GT(s.legs[1].p_BThigh.y(), 0.0);  // FL on the left
  EXPECT_LT(s.legs[2].p_BThigh.x(), 0.0);  // RR behind
  config::ControllerConfig bad = Shipped();
  bad.terrain.vfa.window_cells = 40;
  EXPECT_THROW(MakeVfaSettings(bad, Aliengo()), std::invalid_argument);
}

TEST(FootholdAdapter, BlindNoMapAndOldMapsLeaveTheWholePlaneSaidOncePerChange) {
  auto maps = std::make_unique<MapSource>();
  std::vector<std::string> lines;
  FootholdAdapter adapter(MakeVfaSettings(Shipped(), Aliengo()), maps.get(),
                          [&](std::string_view line) { lines.emplace_back(line); });
  std::array<terrain::FootholdQuery, 1> q{terrain::testing::QueryAt(0.53, 0.0, 0.12, 0)};
  std::array<terrain::FootholdAdaptation, 1> out;
  const auto now = terrain::testing::MapTime();

  EXPECT_EQ(adapter.Adapt(q, /*use_map=*/true, now, out), terrain::AdaptStatus::kNoMap);
  EXPECT_EQ(adapter.Adapt(q, true, now, out), terrain::AdaptStatus::kNoMap);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "no elevation map: the safe regions are the whole plane");
  EXPECT_FALSE(out[0].has_region);
  EXPECT_EQ(out[0].p_W, q[0].p_ref_W);

  PublishGapMap(maps.get());
  EXPECT_EQ(adapter.Adapt(q, /*use_map=*/false, now, out), terrain::AdaptStatus::kDisabled);
  EXPECT_FALSE(out[0].has_region);
  EXPECT_EQ(adapter.Adapt(q, true, now + std::chrono::seconds(2), out),
            terrain::AdaptStatus::kMapTooOld);
  EXPECT_FALSE(out[0].has_region);
  EXPECT_EQ(adapter.Adapt(q, true, now, out), terrain::AdaptStatus::kAdapted);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "blind walk: footholds not adapted, no safe regions");
  EXPECT_EQ(lines[2],
            "the latest elevation map is 2 s old (at most 0.5 s): the safe regions are "
            "the whole plane");
  EXPECT_EQ(lines[3], "footholds adapted on elevation map #1");
  EXPECT_EQ(adapter.counts()[static_cast<std::size_t>(terrain::AdaptStatus::kNoMap)], 2u);
}

TEST(FootholdAdapter, AMapAidedFootholdLeavesTheGapAndItsTargetGetsTheRegion) {
  auto maps = std::make_unique<MapSource>();
  PublishGapMap(maps.get());
  FootholdAdapter adapter(MakeVfaSettings(Shipped(), Aliengo()), maps.get(),
                          [](std::string_view) {});
  std::array<terrain::FootholdQuery, 1> q{terrain::testing::QueryAt(0.53, 0.0, 0.12, 0)};
  q[0].p_liftoff_W = Eigen::Vector3d(0.43, 0.0, 0.1465);
  std::array<terrain::FootholdAdaptation, 1> out;
  ASSERT_EQ(adapter.Adapt(q, true, terrain::testing::MapTime(), out),
            terrain::AdaptStatus::kAdapted);
  EXPECT_LT(out[0].p_W.x(), 0.50);

  mpc::TouchdownTarget target;
  target.p_WF = q[0].p_ref_W;
  ApplyToTouchdown(out[0], &target);
  EXPECT_EQ(target.p_WF, out[0].p_W);
  ASSERT_TRUE(target.has_region);
  EXPECT_EQ(target.region.A, out[0].region.A);
  EXPECT_EQ(target.region.b, out[0].region.b);
  EXPECT_EQ(target.normal_W, out[0].region.normal_W);
  // As the MPC's foot-placement term reads it: inside at the foothold, outside in the gap.
  EXPECT_GE((target.region.A * target.p_WF + target.region.b).minCoeff(), 0.0);
  EXPECT_LT((target.region.A * Eigen::Vector3d(0.55, 0.0, 0.0265) + target.region.b).minCoeff(),
            0.0);

  // Without a region the target keeps its normal and allows the whole plane.
  terrain::FootholdAdaptation none;
  none.p_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  none.has_region = false;
  target.normal_W = Eigen::Vector3d(0.0, 0.6, 0.8);
  ApplyToTouchdown(none, &target);
  EXPECT_FALSE(target.has_region);
  EXPECT_EQ(target.p_WF, none.p_W);
  EXPECT_EQ(target.normal_W, Eigen::Vector3d(0.0, 0.6, 0.8));
}

TEST(FootholdAdapter, AllocatesNothingWhileItsStatusHolds) {
  auto maps = std::make_unique<MapSource>();
  PublishGapMap(maps.get());
  int lines = 0;
  FootholdAdapter adapter(MakeVfaSettings(Shipped(), Aliengo()), maps.get(),
                          [&](std::string_view) { ++lines; });
  std::array<terrain::FootholdQuery, 4> q;
  for (int leg = 0; leg < 4; ++leg) {
    q[static_cast<std::size_t>(leg)] =
        terrain::testing::QueryAt(leg < 2 ? 0.53 : 0.10, leg % 2 == 0 ? -0.13 : 0.13, 0.12, leg);
  }
  auto out = std::make_unique<std::array<terrain::FootholdAdaptation, 4>>();
  adapter.Adapt(q, true, terrain::testing::MapTime(), *out);  // says its status once
  Eigen::internal::set_is_malloc_allowed(false);
  const long before = g_news.load();
  for (int k = 0; k < 50; ++k) adapter.Adapt(q, true, terrain::testing::MapTime(), *out);
  const long after = g_news.load();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(lines, 1);
  EXPECT_EQ(adapter.status(), terrain::AdaptStatus::kAdapted);
}

}  // namespace
}  // namespace surefoot::daemon
