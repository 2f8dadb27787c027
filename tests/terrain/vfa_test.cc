// The VFA on synthetic maps: flat ground, a step, a hole between planks wider than the foot, a
// missing plank whose floor is out of reach, a slope, noise, missing cells, a foothold whose
// closest safe point lies across a gap; the statuses without a usable map; the region's
// half-spaces; the knee against the model's forward kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/algorithms.h"
#include "model/robot_model.h"
#include "terrain/vfa.h"
#include "tests/terrain/synthetic_maps.h"
#include "tests/testing/aliengo.h"

namespace surefoot::terrain {
namespace {

using testing::MakeMap;
using testing::MapTime;
using testing::QueryAt;
using testing::TestSettings;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every cell centre the region contains (margin > 0) is a safe cell, and the chosen foothold
// lies inside; the polygon's corners lie on two of its edges' planes each; the normal lies in
// every half-space's plane.
void ExpectRegionConsistent(const FootholdAdaptation& a) {
  ASSERT_TRUE(a.has_region);
  const SafeRegion& r = a.region;
  EXPECT_GE(r.Margin(a.p_W), -1e-9);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.A.row(k).norm(), 1.0, 1e-9);
    EXPECT_NEAR(r.A.row(k).dot(r.normal_W), 0.0, 1e-9);
    const Eigen::Vector3d& v = r.vertices_W[static_cast<std::size_t>(k)];
    EXPECT_NEAR(r.A.row(k).dot(v) + r.b(k), 0.0, 1e-9);
    EXPECT_NEAR(r.A.row((k + 3) % 4).dot(v) + r.b((k + 3) % 4), 0.0, 1e-9);
  }
  for (int u = 0; u < a.window; ++u) {
    for (int v = 0; v < a.window; ++v) {
      const Eigen::Vector3d p(a.CellX(u), a.CellY(v), a.height(u, v));
      if (std::isfinite(p.z()) && r.Margin(p) > 1e-9) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kSafe) << "cell " << u << ", " << v;
      }
    }
  }
}

int Count(const FootholdAdaptation& a, CellVerdict verdict) {
  int n = 0;
  for (int u = 0; u < a.window; ++u) {
    for (int v = 0; v < a.window; ++v) n += a.verdict(u, v) == verdict ? 1 : 0;
  }
  return n;
}

TEST(Vfa, FlatGroundIsSafeAndTheRegionIsTheWholeWindow) {
  const auto map = MakeMap([](double, double) { return 0.0; });
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), QueryAt(0.30, 0.10, 0.0), MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_EQ(a.window, 15);
  EXPECT_EQ(a.safe_cells, 225);
  EXPECT_EQ(a.chosen_u, 7);
  EXPECT_EQ(a.chosen_v, 7);
  // The reference stands; its height is the ground plus a foot radius.
  EXPECT_NEAR((a.p_W - Eigen::Vector3d(0.30, 0.10, 0.0265)).norm(), 0.0, 1e-9);
  // The 30 cm square around the reference's cell, as four axis-aligned half-spaces.
  const SafeRegion& r = a.region;
  EXPECT_NEAR((r.normal_W - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-9);
  Eigen::Matrix<double, 4, 3> A;
  A << 0, 1, 0, -1, 0, 0, 0, -1, 0, 1, 0, 0;
  EXPECT_NEAR((r.A - A).norm(), 0.0, 1e-9) << r.A;
  EXPECT_NEAR(r.vertices_W[0].x(), 0.30 - 0.15, 1e-9);
  EXPECT_NEAR(r.vertices_W[2].x(), 0.30 + 0.15, 1e-9);
  EXPECT_NEAR(r.vertices_W[0].y(), 0.10 - 0.15, 1e-9);
  EXPECT_NEAR(r.vertices_W[2].y(), 0.10 + 0.15, 1e-9);
  ExpectRegionConsistent(a);
}

TEST(Vfa, AStepMakesItsEdgesUnsafeAndTheRegionStaysOnOneSide) {
  // Ground at 0 for x < 0.41, a 10 cm step up beyond (between the cells at 0.40 and 0.42).
  const auto map = MakeMap([](double x, double) { return x < 0.41 ? 0.0 : 0.10; });
  FootholdAdaptation a;
  FootholdQuery q = QueryAt(0.42, 0.0, 0.10);  // the reference just on the step's top
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  // Cells within the edge radius (5 cm) of the step are edges, on both sides; none farther.
  for (int u = 0; u < a.window; ++u) {
    const double x = a.CellX(u);
    const double to_step = std::abs(x - 0.41);
    for (int v = 0; v < a.window; ++v) {
      if (to_step < 0.04) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kEdge) << "x " << x;
      }
      if (to_step > 0.045 && x > 0.41) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kSafe) << "x " << x;
      }
    }
  }
  // The closest safe cell is on the top, at least the edge radius from the step.
  EXPECT_NEAR(a.p_W.x(), 0.46, 1e-9);
  EXPECT_NEAR(a.p_W.z(), 0.10 + 0.0265, 1e-6);  // heights are floats
  EXPECT_GT(a.region.vertices_W[0].x(), 0.41);  // the whole region on the top
  ExpectRegionConsistent(a);
}

TEST(Vfa, ACalfOverAStepDownBehindTheFootCollides) {
  // A 15 cm step down at x = 0.51 in the walking direction: just past it, the backward-bent calf
  // of a foot on the low side passes over the high side.
  const auto map = MakeMap([](double x, double) { return x < 0.51 ? 0.15 : 0.0; });
  FootholdQuery q = QueryAt(0.62, 0.0, 0.0);
  q.p_liftoff_W = Eigen::Vector3d(0.66, 0.0, 0.0265);  // (no swing over the step)
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_GT(Count(a, CellVerdict::kLegCollision), 0);
  for (int u = 0; u < a.window; ++u) {
    for (int v = 0; v < a.window; ++v) {
      const double x = a.CellX(u);
      // Low side, past the edge radius, with the knee (about 15 cm behind the foot) still over
      // the high side: the calf collides. Far enough on, it does not.
      if (x > 0.555 && x < 0.60) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kLegCollision) << x;
      }
      if (x > 0.71) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kSafe) << x;
      }
    }
  }
  EXPECT_GT(a.p_W.x(), 0.60);
  ExpectRegionConsistent(a);
}

TEST(Vfa, AHoleBetweenPlanksWiderThanTheFootIsAvoided) {
  // Planks 12 cm high with an 8 cm gap (wider than the 5.3 cm foot) whose floor the map sees.
  const auto map = MakeMap([](double x, double) { return x > 0.51 && x < 0.59 ? 0.0 : 0.12; });
  FootholdQuery q = QueryAt(0.53, 0.0, 0.12);  // the reference in the gap, nearer the first plank
  q.p_liftoff_W = Eigen::Vector3d(0.43, 0.0, 0.12 + 0.0265);
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  for (int u = 0; u < a.window; ++u) {
    const double x = a.CellX(u);
    for (int v = 0; v < a.window; ++v) {
      if (x > 0.47 && x < 0.63) {
        EXPECT_NE(a.verdict(u, v), CellVerdict::kSafe) << "x " << x;
      }
    }
  }
  // The foothold on the first plank, clear of the gap; the region entirely on that plank.
  EXPECT_NEAR(a.p_W.x(), 0.46, 1e-9);
  EXPECT_NEAR(a.p_W.z(), 0.12 + 0.0265, 1e-6);  // heights are floats
  EXPECT_LT(a.region.vertices_W[1].x(), 0.51);
  for (double x = 0.515; x < 0.59; x += 0.01) {
    EXPECT_LT(a.region.Margin(Eigen::Vector3d(x, 0.0, 0.0)), 0.0) << "gap x " << x;
  }
  ExpectRegionConsistent(a);
}

TEST(Vfa, TheClosestSafePointAcrossAGapIsChosenAndTheRegionIsOnTheFarSide) {
  // A missing plank: a 25 cm hole from x = 0.50 to 0.75, floor 12 cm down. The reference falls
  // in the hole near its far edge: the closest safe cell is across it, on the far plank.
  const auto map = MakeMap([](double x, double) { return x > 0.51 && x < 0.75 ? 0.0 : 0.12; });
  FootholdQuery q = QueryAt(0.72, 0.0, 0.12);
  q.p_liftoff_W = Eigen::Vector3d(0.45, 0.0, 0.12 + 0.0265);
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_NEAR(a.p_W.x(), 0.80, 1e-9);           // the first cell clear of the far edge
  EXPECT_NEAR(a.p_W.z(), 0.12 + 0.0265, 1e-6);  // heights are floats
  EXPECT_GT(a.region.vertices_W[0].x(), 0.75);  // nothing of the hole in the region
  EXPECT_LT(a.region.Margin(q.p_ref_W), 0.0);
  ExpectRegionConsistent(a);
}

TEST(Vfa, TheFloorOfAMissingPlankIsOutOfReach) {
  // The middle of a 24 cm x 42 cm hole, 12 cm deep: flat, no edge nearby, but with the base at
  // its height over the planks the foot would have to reach 0.49 m (> 0.46 m). The window (30 cm)
  // holds no safe cell: the reference stands, without a region.
  const auto map = MakeMap(
      [](double x, double y) { return x > 0.41 && x < 0.65 && std::abs(y) < 0.21 ? 0.0 : 0.12; });
  FootholdQuery q = QueryAt(0.52, 0.0, 0.12);
  q.p_liftoff_W = Eigen::Vector3d(0.36, 0.0, 0.12 + 0.0265);
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kNoSafeCell);
  EXPECT_FALSE(a.has_region);
  EXPECT_EQ(a.verdict(7, 7), CellVerdict::kUnreachable);
  EXPECT_EQ(Count(a, CellVerdict::kUnreachable), 8 * 15);  // x = 0.46 .. 0.60, 5 cm from the walls
  EXPECT_EQ(a.safe_cells, 0);
}

TEST(Vfa, AGentleSlopeIsSafeWithItsNormalAndASteepOneIsNot) {
  const double gentle = 10.0 * M_PI / 180.0;
  const auto map = MakeMap([&](double x, double) { return std::tan(gentle) * x; });
  const double z = std::tan(gentle) * 0.30;
  FootholdQuery q = QueryAt(0.30, 0.0, z);
  q.p_liftoff_W = Eigen::Vector3d(0.20, 0.0, std::tan(gentle) * 0.20 + 0.0265);
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), q, MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_EQ(a.safe_cells, 225);
  const Eigen::Vector3d n(-std::sin(gentle), 0.0, std::cos(gentle));
  EXPECT_NEAR((a.region.normal_W - n).norm(), 0.0, 1e-6);
  // On the surface under the reference, the foot sphere touching it.
  EXPECT_NEAR(a.p_W.z(), z + 0.0265 / std::cos(gentle), 1e-6);
  ExpectRegionConsistent(a);

  const double steep = 30.0 * M_PI / 180.0;  // beyond max_slope_rad = 0.35 (20 degrees)
  const auto steep_map = MakeMap([&](double x, double) { return std::tan(steep) * x; });
  FootholdQuery qs = QueryAt(0.30, 0.0, std::tan(steep) * 0.30);
  Adapt(steep_map.get(), TestSettings(), qs, MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kNoSafeCell);
  EXPECT_FALSE(a.has_region);
  EXPECT_EQ(Count(a, CellVerdict::kSteep), 225);
  EXPECT_EQ(a.p_W, qs.p_ref_W);
}

TEST(Vfa, TheMapsNoiseLeavesFlatGroundSafe) {
  // The simulated map's 3 mm noise, seeded, on 20 maps: not one cell judged unsafe.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto map = MakeMap([](double, double) { return 0.0; }, -1.0, -1.0, 100, 100,
                             testing::kSigma, testing::kSigma, seed);
    FootholdAdaptation a;
    Adapt(map.get(), TestSettings(), QueryAt(0.30, 0.10, 0.0), MapTime(), &a);
    ASSERT_EQ(a.status, AdaptStatus::kAdapted);
    EXPECT_EQ(a.safe_cells, 225) << "seed " << seed;
  }
}

TEST(Vfa, NoiseTheMapAdmitsIsUncertainAndNoiseItHidesIsRough) {
  // 3 cm noise: with its variance in the map every cell is uncertain; a map that claims 3 mm
  // for the same heights shows them rough or edged instead, never safe for most cells.
  const auto honest =
      MakeMap([](double, double) { return 0.0; }, -1.0, -1.0, 100, 100, 0.03, 0.03, 5);
  FootholdAdaptation a;
  Adapt(honest.get(), TestSettings(), QueryAt(0.30, 0.10, 0.0), MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kNoSafeCell);
  EXPECT_EQ(Count(a, CellVerdict::kUncertain), 225);

  const auto lying =
      MakeMap([](double, double) { return 0.0; }, -1.0, -1.0, 100, 100, 0.03, testing::kSigma, 5);
  Adapt(lying.get(), TestSettings(), QueryAt(0.30, 0.10, 0.0), MapTime(), &a);
  EXPECT_LT(a.safe_cells, 20);
  EXPECT_GT(Count(a, CellVerdict::kEdge) + Count(a, CellVerdict::kRough), 200);
}

TEST(Vfa, MissingCellsAndTheirSurroundingsAreUnsafe) {
  // An unseen 10 cm square around the reference.
  const auto map = MakeMap([](double x, double y) {
    return std::abs(x - 0.30) < 0.05 && std::abs(y - 0.10) < 0.05 ? kNaN : 0.0;
  });
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), QueryAt(0.30, 0.10, 0.0), MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_EQ(a.verdict(7, 7), CellVerdict::kMissing);
  EXPECT_EQ(Count(a, CellVerdict::kMissing), 25);
  for (int u = 0; u < a.window; ++u) {
    for (int v = 0; v < a.window; ++v) {
      const double dx = std::max(0.0, std::abs(a.CellX(u) - 0.30) - 0.04);
      const double dy = std::max(0.0, std::abs(a.CellY(v) - 0.10) - 0.04);
      const double to_patch = std::hypot(dx, dy);  // to the nearest missing cell's centre
      if (a.verdict(u, v) == CellVerdict::kMissing) continue;
      if (to_patch <= 0.05 - 1e-9) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kEdge) << u << "," << v;
      }
      if (to_patch > 0.05 + 1e-9) {
        EXPECT_EQ(a.verdict(u, v), CellVerdict::kSafe) << u << "," << v;
      }
    }
  }
  EXPECT_GT((a.p_W.head<2>() - Eigen::Vector2d(0.30, 0.10)).norm(), 0.09);
  ExpectRegionConsistent(a);
}

TEST(Vfa, AWindowReachingOffTheMapCountsThoseCellsMissing) {
  // The map ends at x = 0.98 (cells -1.0 .. 0.98); the reference 6 cm before its end.
  const auto map = MakeMap([](double, double) { return 0.0; });
  FootholdAdaptation a;
  Adapt(map.get(), TestSettings(), QueryAt(0.92, 0.0, 0.0), MapTime(), &a);
  ASSERT_EQ(a.status, AdaptStatus::kAdapted);
  EXPECT_EQ(Count(a, CellVerdict::kMissing), 4 * 15);  // x = 1.00 .. 1.06
  EXPECT_EQ(a.verdict(7, 7), CellVerdict::kSafe);      // 6 cm from the border
  EXPECT_LT(a.region.vertices_W[1].x(), 0.99);
  ExpectRegionConsistent(a);

  Adapt(map.get(), TestSettings(), QueryAt(1.50, 0.0, 0.0), MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kOffMap);
  EXPECT_FALSE(a.has_region);
}

TEST(Vfa, WithoutAUsableMapTheReferenceStandsWithoutARegion) {
  const auto map = MakeMap([](double, double) { return 0.0; });
  const FootholdQuery q = QueryAt(0.30, 0.10, 0.0);
  FootholdAdaptation a;
  const auto expect_plane = [&](AdaptStatus status) {
    EXPECT_EQ(a.status, status) << ToString(a.status);
    EXPECT_FALSE(a.has_region);
    EXPECT_EQ(a.p_W, q.p_ref_W);
  };
  VfaSettings off = TestSettings();
  off.enabled = false;
  Adapt(map.get(), off, q, MapTime(), &a);
  expect_plane(AdaptStatus::kDisabled);
  Adapt(nullptr, TestSettings(), q, MapTime(), &a);
  expect_plane(AdaptStatus::kNoMap);
  const auto empty = std::make_unique<ElevationMap>();
  Adapt(empty.get(), TestSettings(), q, MapTime(), &a);
  expect_plane(AdaptStatus::kNoMap);
  // max_map_age_s = 0.5: fresh at 0.5 s, too old after; a stamp that far ahead is refused too.
  Adapt(map.get(), TestSettings(), q, MapTime() + std::chrono::milliseconds(500), &a);
  EXPECT_EQ(a.status, AdaptStatus::kAdapted);
  Adapt(map.get(), TestSettings(), q, MapTime() + std::chrono::milliseconds(501), &a);
  expect_plane(AdaptStatus::kMapTooOld);
  EXPECT_NEAR(a.map_age_s, 0.501, 1e-9);
  Adapt(map.get(), TestSettings(), q, MapTime() - std::chrono::milliseconds(501), &a);
  expect_plane(AdaptStatus::kMapTooOld);
  FootholdQuery bad = q;
  bad.p_liftoff_W.x() = kNaN;
  Adapt(map.get(), TestSettings(), bad, MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kBadQuery);
  bad = q;
  bad.leg = 4;
  Adapt(map.get(), TestSettings(), bad, MapTime(), &a);
  EXPECT_EQ(a.status, AdaptStatus::kBadQuery);
}

TEST(Vfa, ASwingOverAWallCollides) {
  // A 20 cm wall 4 cm thick across the swing's path halfway, 25 cm behind the reference (beyond
  // the calf, whose knee is about 16 cm behind the foot): the foot's path (apex 8 cm) hits it;
  // with no wall the same query is safe.
  const auto wall = MakeMap([](double x, double) { return x > 0.13 && x < 0.17 ? 0.20 : 0.0; });
  FootholdQuery q = QueryAt(0.40, 0.0, 0.0);
  q.p_liftoff_W = Eigen::Vector3d(-0.10, 0.0, 0.0265);
  FootholdAdaptation a;
  Adapt(wall.get(), TestSettings(), q, MapTime(), &a);
  EXPECT_EQ(a.verdict(7, 7), CellVerdict::kSwingCollision);
  const auto flat = MakeMap([](double, double) { return 0.0; });
  Adapt(flat.get(), TestSettings(), q, MapTime(), &a);
  EXPECT_EQ(a.verdict(7, 7), CellVerdict::kSafe);
}

TEST(Vfa, AdaptAllAdaptsEachQuery) {
  const auto map = MakeMap([](double x, double) { return x > 0.51 && x < 0.59 ? 0.0 : 0.12; });
  std::array<FootholdQuery, 4> queries;
  for (int leg = 0; leg < 4; ++leg) {
    queries[static_cast<std::size_t>(leg)] =
        QueryAt(leg < 2 ? 0.54 : 0.10, leg % 2 == 0 ? -0.13 : 0.13, 0.12, leg);
  }
  std::array<FootholdAdaptation, 4> out;
  AdaptAll(map.get(), TestSettings(), queries, MapTime(), out);
  for (int leg = 0; leg < 4; ++leg) {
    FootholdAdaptation one;
    Adapt(map.get(), TestSettings(), queries[static_cast<std::size_t>(leg)], MapTime(), &one);
    EXPECT_EQ(out[static_cast<std::size_t>(leg)].leg, leg);
    EXPECT_EQ(out[static_cast<std::size_t>(leg)].p_W, one.p_W);
  }
  EXPECT_NE(out[0].p_W, queries[0].p_ref_W);                      // front feet moved out of the gap
  EXPECT_EQ(out[2].p_W.head<2>(), queries[2].p_ref_W.head<2>());  // hind feet stay
}

TEST(Vfa, TheKneeAgreesWithTheModelsForwardKinematics) {
  const model::RobotModel& model = surefoot::testing::Aliengo();
  const std::array<VfaLeg, kNumLegs> legs = MakeVfaLegs(model);
  model::RobotData data(model);
  model::Configuration config;
  config.X_WB = Eigen::Isometry3d::Identity();
  config.X_WB.translation() = Eigen::Vector3d(0.3, -0.2, 0.4);
  config.X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const double thigh : {0.5, 0.67, 0.9, 1.2}) {
    for (const double calf : {-0.9, -1.3, -1.8}) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        config.q = model::Vector12::Zero();
        config.q[3 * leg + 1] = thigh;
        config.q[3 * leg + 2] = calf;
        model::CalcForwardKinematics(model, config, &data);
        const Eigen::Vector3d p_WF = config.X_WB * data.p_BF[static_cast<std::size_t>(leg)];
        const Eigen::Vector3d p_WK =
            data.X_WBody[static_cast<std::size_t>(model::BodyIndex(leg, 2))].translation();
        const Eigen::Vector3d knee =
            CalcKneePosition(legs[static_cast<std::size_t>(leg)], config.X_WB, p_WF);
        EXPECT_LT((knee - p_WK).norm(), 1e-6)
            << "leg " << leg << " thigh " << thigh << " calf " << calf;
      }
    }
  }
}

TEST(Vfa, SettingsOutOfRangeAreRefusedByName) {
  VfaSettings s = TestSettings();
  EXPECT_NO_THROW(ValidateVfaSettings(s));
  s.window_cells = 14;
  try {
    ValidateVfaSettings(s);
    FAIL() << "an even window passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("terrain.vfa.window_cells = 14"), std::string::npos)
        << e.what();
  }
  s = TestSettings();
  s.min_leg_extension_m = 0.5;
  EXPECT_THROW(ValidateVfaSettings(s), std::invalid_argument);
  s = TestSettings();
  s.max_map_age_s = kNaN;
  EXPECT_THROW(ValidateVfaSettings(s), std::invalid_argument);
}

}  // namespace
}  // namespace surefoot::terrain
