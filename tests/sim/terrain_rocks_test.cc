// Loose rocks: placed at rest without overlaps, and free to slide under a side push.
#include <gtest/gtest.h>

#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using testing::TestWorld;

TEST(TerrainRocks, RestWhereTheyArePlaced) {
  // Overlapping or floating rocks would jump or fall when the world starts.
  TestWorld w;
  RockFieldSpec s;  // 30 boxes and spheres, 5-12 cm, on 2 m x 1 m
  w.Build(TerrainSpec{.field = s}, 11);
  w.Run(1.0);
  const TerrainTruth truth = w.terrain().truth();
  ASSERT_EQ(truth.rocks.size(), 30u);
  for (const RockTruth& r : truth.rocks) EXPECT_LT(r.displacement, 5e-3) << "rock " << r.index;
}

TEST(TerrainRocks, RockSlidesUnderASidePush) {
  // A 1 kg, 10 cm box with friction 0.5 needs 4.9 N to slide; push it with 20 N for 0.5 s.
  TestWorld w;
  RockFieldSpec s;
  s.count = 1;
  s.sphere_share = 0.0;
  s.size = {0.10, 0.10};
  s.mass = {1.0, 1.0};
  w.Build(TerrainSpec{.field = s}, 2);
  const Eigen::Vector3d p0 = w.terrain().truth().rocks.at(0).p_W_initial;
  dBodyID rock = nullptr;
  for (dGeomID g : w.terrain().geoms()) {
    if (dGeomGetBody(g) != nullptr) rock = dGeomGetBody(g);
  }
  ASSERT_NE(rock, nullptr);
  for (int i = 0; i < 500; ++i) {
    dBodyAddForceAtPos(rock, 0.0, 20.0, 0.0, p0.x(), p0.y(), 0.05);
    w.Step();
  }
  const RockTruth r = w.terrain().truth().rocks.at(0);
  EXPECT_GT(r.displacement, 0.2);  // sliding: (20 - 4.9) / 1 / 2 * 0.5^2 = 1.9 m without tipping
  EXPECT_GT(r.p_W.y() - p0.y(), 0.2);
}

TEST(TerrainRocks, MoreRocksThanFitAreRefused) {
  TestWorld w;
  RockFieldSpec s;
  s.count = 500;
  try {
    w.Build(TerrainSpec{.field = s}, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "terrain: rocks: count 500 does not fit: at most 55 rocks of size up to 0.12 m "
                 "fit in 2 x 1 m");
  }
}

}  // namespace
}  // namespace surefoot::sim
