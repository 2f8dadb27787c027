// Steps and rough blocks: static boxes at the drawn heights, and the nominal height that start
// placement and evaluation read.
#include <gtest/gtest.h>

#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using testing::TestWorld;

StepsSpec ThreeSteps() {
  StepsSpec s;
  s.start_x = {1.0, 1.0};
  s.step_count = 3;
  s.step_run = {0.3, 0.3};
  s.step_rise = {0.05, 0.05};
  s.plateau_length = 2.0;
  s.rough_start = 0.5;
  s.rough_length = 0.6;
  s.rough_cell = 0.15;
  s.rough_height = {-0.03, 0.03};
  return s;
}

TEST(TerrainSteps, StepsRiseByTheirRise) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = ThreeSteps()}, 1);
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(0.9, 0.0), 0.0);
  EXPECT_NEAR(t.NominalHeightAt(1.15, 0.0), 0.05, 1e-12);
  EXPECT_NEAR(t.NominalHeightAt(1.45, 0.0), 0.10, 1e-12);
  EXPECT_NEAR(t.NominalHeightAt(1.75, 0.0), 0.15, 1e-12);
  EXPECT_NEAR(t.NominalHeightAt(2.1, 0.0), 0.15, 1e-12);   // plateau before the rough patch
  EXPECT_NEAR(t.NominalHeightAt(3.5, 0.0), 0.15, 1e-12);   // plateau after it
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(1.45, 0.6), 0.0);     // beside the 1 m wide steps
}

TEST(TerrainSteps, RoughBlocksVaryWithinTheirRange) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = ThreeSteps()}, 1);
  // The patch spans x in [2.4, 3.0]: 4 x 7 blocks of 0.15 m x 0.143 m.
  double lowest = 1.0, highest = -1.0;
  for (double x = 2.475; x < 3.0; x += 0.15) {
    for (double y = -0.43; y < 0.45; y += 1.0 / 7.0) {
      const double h = t.NominalHeightAt(x, y);
      lowest = std::min(lowest, h);
      highest = std::max(highest, h);
    }
  }
  EXPECT_GE(lowest, 0.12 - 1e-12);
  EXPECT_LE(highest, 0.18 + 1e-12);
  EXPECT_GT(highest - lowest, 0.02);  // 28 draws over 6 cm are not all alike
}

TEST(TerrainSteps, RoughPatchBeyondThePlateauIsRefused) {
  TestWorld w;
  StepsSpec s = ThreeSteps();
  s.rough_start = 1.8;
  try {
    w.Build(TerrainSpec{.field = s}, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "terrain: steps: rough_start + rough_length = 2.4 exceeds plateau_length 2");
  }
}

}  // namespace
}  // namespace surefoot::sim
