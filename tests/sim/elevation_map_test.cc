// The simulated elevation map: the plank field looks flat within the noise, missing planks show
// as holes, the map follows the robot in whole cells at its rate, and its noise is seeded.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/elevation_map.h"
#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using std::chrono::milliseconds;
using testing::TestWorld;

constexpr double kTop = 0.12;     // PlankFieldSpec's default plank top
constexpr double kSigma = 0.003;  // ElevationMapSettings' default noise

Eigen::Isometry3d BaseAt(double x, double y, double z) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(x, y, z);
  return X_WB;
}

PlankFieldSpec Planks() {
  PlankFieldSpec s;
  s.start_x = {1.0, 1.0};  // rows 0..3 at x in [1.0, 2.015], planks at |y| in [0.0025, 0.2025]
  return s;
}

// Heights of the cells whose centres lie in [x0, x1] x [y0, y1].
std::vector<double> CellsIn(const HeightGrid& g, double x0, double x1, double y0, double y1) {
  std::vector<double> out;
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      if (g.CellX(i) >= x0 && g.CellX(i) <= x1 && g.CellY(j) >= y0 && g.CellY(j) <= y1) {
        out.push_back(g.at(i, j));
      }
    }
  }
  return out;
}

TEST(ElevationMap, PlankFieldLooksFlatWithinTheNoise) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = Planks()}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{}, 7);
  ASSERT_TRUE(mapper.Update(milliseconds(0), BaseAt(1.5, 0.0, 0.52)));
  // The whole field, its 5 mm gaps between rows and along the centreline included.
  const std::vector<double> cells = CellsIn(mapper.map(), 1.0, 2.015, -0.2, 0.2);
  ASSERT_GT(cells.size(), 900u);
  double sum = 0.0, sum2 = 0.0, worst = 0.0;
  for (const double h : cells) {
    ASSERT_FALSE(std::isnan(h));
    sum += h - kTop;
    sum2 += (h - kTop) * (h - kTop);
    worst = std::max(worst, std::abs(h - kTop));
  }
  const double n = static_cast<double>(cells.size());
  EXPECT_NEAR(sum / n, 0.0, 3.0 * kSigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), kSigma, 0.1 * kSigma);  // a gap seen would add 2-12 cm
  EXPECT_LT(worst, 5.0 * kSigma);
}

TEST(ElevationMap, MissingPlanksShowAsHoles) {
  TestWorld w;
  PlankFieldSpec s = Planks();
  s.missing = {3, 4};  // row 1 left (x in [1.255, 1.505], y > 0), row 2 right
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{}, 7);
  mapper.Update(milliseconds(0), BaseAt(1.5, 0.0, 0.52));
  // Outboard of the beam the hole goes down to the ground, 12 cm below the planks.
  const std::vector<double> hole = CellsIn(mapper.map(), 1.28, 1.48, 0.07, 0.18);
  ASSERT_GT(hole.size(), 50u);
  for (const double h : hole) EXPECT_LT(h, kTop - 0.1);
  // Its neighbour on the other side of the beam is there.
  for (const double h : CellsIn(mapper.map(), 1.28, 1.48, -0.18, -0.07)) EXPECT_NEAR(h, kTop, 5 * kSigma);
}

TEST(ElevationMap, NothingSeenBeyondTheDepthRangeIsUnknown) {
  TestWorld w;
  PlankFieldSpec s = Planks();
  s.missing = {3};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  ElevationMapSettings settings;
  settings.max_depth = 0.45;  // from a base at 0.52 m: the ground is out of range, planks are not
  ElevationMapper mapper(t, settings, 7);
  mapper.Update(milliseconds(0), BaseAt(1.5, 0.0, 0.52));
  for (const double h : CellsIn(mapper.map(), 1.28, 1.48, 0.07, 0.18)) EXPECT_TRUE(std::isnan(h));
  for (const double h : CellsIn(mapper.map(), 1.28, 1.48, -0.18, -0.07)) EXPECT_FALSE(std::isnan(h));
}

TEST(ElevationMap, TiltedPlankShowsLowerAtItsFarEnd) {
  TestWorld w;
  PlankFieldSpec s = Planks();
  s.spring_damping = {150.0, 150.0};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  w.AddBox(100.0 / 9.81, 0.04, 1.125, -0.175, kTop + 0.02);  // tilts plank 0 (row 0, right)
  w.Run(1.0);
  ElevationMapper mapper(t, ElevationMapSettings{.noise_stddev = 0.0}, 7);
  mapper.Update(milliseconds(0), BaseAt(1.5, 0.0, 0.52));
  int i = 0, j = 0;
  ASSERT_TRUE(mapper.map().FindCell(1.04, -0.196, &i, &j));  // near the far edge, off the box
  // A tilt of about 0.28 rad lowers a point 0.146 m out from the hinge by about 4 cm.
  EXPECT_LT(mapper.map().at(i, j), kTop - 0.03);
}

TEST(ElevationMap, UpdatesAtItsRate) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = FlatSpec{}}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{.rate_hz = 10.0}, 7);
  const Eigen::Isometry3d X_WB = BaseAt(0.0, 0.0, 0.4);
  EXPECT_EQ(mapper.map().stamp, std::chrono::nanoseconds(-1));
  EXPECT_TRUE(mapper.Update(milliseconds(3), X_WB));   // the first call always updates
  EXPECT_FALSE(mapper.Update(milliseconds(50), X_WB));
  EXPECT_TRUE(mapper.Update(milliseconds(103), X_WB));
  EXPECT_FALSE(mapper.Update(milliseconds(202), X_WB));
  EXPECT_TRUE(mapper.Update(milliseconds(350), X_WB));  // late: updates once, keeps the phase
  EXPECT_EQ(mapper.map().stamp, milliseconds(350));
  EXPECT_FALSE(mapper.Update(milliseconds(400), X_WB));
  EXPECT_TRUE(mapper.Update(milliseconds(403), X_WB));
}

TEST(ElevationMap, FollowsTheRobotInWholeCells) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = FlatSpec{}}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{}, 7);  // 100 x 100 cells of 2 cm
  mapper.Update(milliseconds(0), BaseAt(1.013, -0.027, 0.4));
  const HeightGrid& g = mapper.map();
  EXPECT_EQ(g.rows, 100);
  EXPECT_EQ(g.cols, 100);
  EXPECT_NEAR(g.origin_x, (51 - 50) * 0.02, 1e-12);   // 1.013 m is nearest cell 51
  EXPECT_NEAR(g.origin_y, (-1 - 50) * 0.02, 1e-12);   // -0.027 m is nearest cell -1
  int i = 0, j = 0;
  ASSERT_TRUE(g.FindCell(1.013, -0.027, &i, &j));
  EXPECT_EQ(i, 50);
  EXPECT_EQ(j, 50);
  EXPECT_FALSE(g.FindCell(2.1, 0.0, &i, &j));
}

TEST(ElevationMap, NoiseIsSeeded) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = FlatSpec{}}, 1);
  ElevationMapper a(t, ElevationMapSettings{}, 7);
  ElevationMapper b(t, ElevationMapSettings{}, 7);
  ElevationMapper c(t, ElevationMapSettings{}, 8);
  for (ElevationMapper* m : {&a, &b, &c}) m->Update(milliseconds(0), BaseAt(0.0, 0.0, 0.4));
  EXPECT_EQ(a.map().heights, b.map().heights);
  EXPECT_NE(a.map().heights, c.map().heights);
}


TEST(ElevationMap, ASweepMakesTheSameMapAsAnUpdateAndShowsItOnlyWhenComplete) {
  TestWorld w;
  PlankFieldSpec s = Planks();
  s.missing = {3, 4};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  ElevationMapper whole(t, ElevationMapSettings{}, 7);
  ElevationMapper swept(t, ElevationMapSettings{}, 7);
  const Eigen::Isometry3d X_WB = BaseAt(1.5, 0.0, 0.52);
  ASSERT_TRUE(whole.Update(milliseconds(40), X_WB));
  ASSERT_TRUE(swept.StartSweep(milliseconds(40), X_WB));
  EXPECT_FALSE(swept.StartSweep(milliseconds(60), X_WB));  // not due again before 140 ms
  int calls = 1;
  while (!swept.ContinueSweep(7)) {
    ++calls;
    EXPECT_TRUE(swept.sweeping());
    EXPECT_EQ(swept.map().stamp, std::chrono::nanoseconds(-1));  // the old map until complete
  }
  EXPECT_EQ(calls, 15);  // 100 rows, 7 at a time
  EXPECT_FALSE(swept.sweeping());
  EXPECT_EQ(swept.map().stamp, milliseconds(40));
  EXPECT_EQ(swept.map().origin_x, whole.map().origin_x);
  // Same rays, same noise draws in the same order.
  ASSERT_EQ(swept.map().heights.size(), whole.map().heights.size());
  for (std::size_t k = 0; k < whole.map().heights.size(); ++k) {
    const double a = whole.map().heights[k], b = swept.map().heights[k];
    ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << k;
  }
}

}  // namespace
}  // namespace surefoot::sim
