// One seed, one terrain: the same seed rebuilds it exactly, another seed draws it anew.
#include <gtest/gtest.h>

#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using testing::TestWorld;

TerrainSpec RandomPlanks() {
  PlankFieldSpec s;
  s.start_x = {0.8, 1.2};
  s.spring_stiffness = {600.0, 1400.0};
  s.spring_preload = {30.0, 60.0};
  s.missing_share = 0.25;
  return TerrainSpec{.field = s};
}

struct Drawn {
  std::vector<double> springs;  // stiffness, preload per present plank
  std::vector<int> missing;
  double start_height = 0.0;    // nominal height at x = 0.9, y = -0.1: the deck or the first row
  std::vector<double> rocks;    // initial x, y per rock
};

Drawn Draw(std::uint64_t seed) {
  Drawn d;
  {
    TestWorld w;
    const TerrainTruth t = w.Build(RandomPlanks(), seed).truth();
    for (const PlankTruth& p : t.planks) {
      d.springs.push_back(p.stiffness);
      d.springs.push_back(p.preload);
    }
    d.missing = t.missing_planks;
  }
  TestWorld w;
  for (const RockTruth& r : w.Build(TerrainSpec{.field = RockFieldSpec{}}, seed).truth().rocks) {
    d.rocks.push_back(r.p_W_initial.x());
    d.rocks.push_back(r.p_W_initial.y());
  }
  return d;
}

TEST(TerrainSeed, SameSeedGivesTheSameTerrain) {
  const Drawn a = Draw(42);
  const Drawn b = Draw(42);
  EXPECT_EQ(a.springs, b.springs);
  EXPECT_EQ(a.missing, b.missing);
  EXPECT_EQ(a.rocks, b.rocks);
}

TEST(TerrainSeed, AnotherSeedGivesAnotherTerrain) {
  const Drawn a = Draw(42);
  const Drawn b = Draw(43);
  EXPECT_NE(a.springs, b.springs);
  EXPECT_NE(a.missing, b.missing);
  EXPECT_NE(a.rocks, b.rocks);
}

TEST(TerrainSeed, DrawsStayWithinTheirRanges) {
  TestWorld w;
  const TerrainTruth t = w.Build(RandomPlanks(), 9).truth();
  ASSERT_EQ(t.planks.size(), 6u);  // 8 less round(0.25 x 8)
  for (const PlankTruth& p : t.planks) {
    EXPECT_GE(p.stiffness, 600.0);
    EXPECT_LE(p.stiffness, 1400.0);
    EXPECT_GE(p.preload, 30.0);
    EXPECT_LE(p.preload, 60.0);
  }
}

TEST(TerrainSeed, MissingPlanksLeaveTheOthersSpringsUnchanged) {
  // Parameters come from their own stream: removing a plank does not redraw its neighbours.
  PlankFieldSpec s = std::get<PlankFieldSpec>(RandomPlanks().field);
  s.missing_share = 0.0;
  TestWorld w1;
  const TerrainTruth all = w1.Build(TerrainSpec{.field = s}, 5).truth();
  s.missing = {2};
  TestWorld w2;
  const TerrainTruth fewer = w2.Build(TerrainSpec{.field = s}, 5).truth();
  ASSERT_EQ(fewer.planks.size(), all.planks.size() - 1);
  EXPECT_EQ(fewer.planks[2].index, 3);
  EXPECT_EQ(fewer.planks[2].stiffness, all.planks[3].stiffness);
  EXPECT_EQ(fewer.planks[2].preload, all.planks[3].preload);
}

}  // namespace
}  // namespace surefoot::sim
