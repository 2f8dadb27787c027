// Crushable foam blocks: hold below their threshold, give way above it, stay crushed, and carry a
// softer contact surface than the rigid terrain.
#include <gtest/gtest.h>

#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using testing::TestWorld;

constexpr double kG = 9.81;
constexpr double kThreshold = 100.0;  // N
constexpr double kDepth = 0.04;       // m
constexpr double kBlockX = 1.0 + 0.125;
constexpr double kHeight = 0.10;

// One foam block at (kBlockX, 0), top at kHeight, no decks.
FoamFieldSpec OneFoamBlock() {
  FoamFieldSpec s;
  s.start_x = {1.0, 1.0};
  s.rows = 1;
  s.cols = 1;
  s.crushable_share = 1.0;
  s.crush_threshold = {kThreshold, kThreshold};
  s.crush_depth = {kDepth, kDepth};
  s.deck.length_before = 0.0;
  s.deck.length_after = 0.0;
  return s;
}

constexpr double kEdge = 0.08;              // m, the loading box
constexpr double kSurfaceStiffness = 2e4;   // N/m, FoamFieldSpec's default

// A box carrying `load` newtons set on the block already pressed into the soft surface by
// load / stiffness, so that it does not bounce (an impact would load the block twice over).
dBodyID AddLoad(TestWorld& w, double load) {
  return w.AddBox(load / kG, kEdge, kBlockX, 0.0, kHeight + 0.5 * kEdge - load / kSurfaceStiffness);
}

// Rests a box carrying `load` newtons on the block for `seconds`; returns the block's truth.
BlockTruth BlockUnderLoad(double load, double seconds) {
  TestWorld w;
  w.Build(TerrainSpec{.field = OneFoamBlock()}, 1);
  AddLoad(w, load);
  w.Run(seconds);
  return w.terrain().truth().blocks.at(0);
}

TEST(TerrainFoam, HoldsBelowItsThreshold) {
  const BlockTruth b = BlockUnderLoad(0.8 * kThreshold, 1.0);
  EXPECT_TRUE(b.crushable);
  EXPECT_FALSE(b.broken);
  EXPECT_LT(b.sink, 1e-3);
  EXPECT_NEAR(b.load, 0.8 * kThreshold, 0.05 * kThreshold);  // the lock measures the load
}

TEST(TerrainFoam, GivesWayAboveItsThreshold) {
  const BlockTruth b = BlockUnderLoad(1.3 * kThreshold, 1.0);
  EXPECT_TRUE(b.broken);
  EXPECT_GT(b.sink, 0.9 * kDepth);        // down to its crush depth
  EXPECT_LT(b.sink, kDepth + 2e-3);       // and no further
}

TEST(TerrainFoam, CrushedBlockStaysDownWhenUnloaded) {
  TestWorld w;
  w.Build(TerrainSpec{.field = OneFoamBlock()}, 1);
  dBodyID box = AddLoad(w, 1.3 * kThreshold);
  w.Run(1.0);
  dBodySetPosition(box, kBlockX, 0.0, 1.0);
  dBodySetLinearVel(box, 0.0, 0.0, 0.0);
  dBodySetGravityMode(box, 0);
  w.Run(0.5);
  EXPECT_GT(w.terrain().truth().blocks.at(0).sink, 0.9 * kDepth);
}

TEST(TerrainFoam, SurfaceIsSofterThanRigidTerrain) {
  // A 50 N box sinks into the foam's surface by about load / stiffness (2.5 mm at 2e4 N/m);
  // on the rigid ground beside it, by a fraction of a millimetre.
  TestWorld w;
  w.Build(TerrainSpec{.field = OneFoamBlock()}, 1);
  const double edge = 0.08;
  dBodyID on_foam = w.AddBox(50.0 / kG, edge, kBlockX, 0.0, kHeight + 0.5 * edge);
  dBodyID on_ground = w.AddBox(50.0 / kG, edge, kBlockX, 0.5, 0.5 * edge);
  w.Run(1.0);
  const double foam_sink = kHeight + 0.5 * edge - dBodyGetPosition(on_foam)[2];
  const double ground_sink = 0.5 * edge - dBodyGetPosition(on_ground)[2];
  EXPECT_NEAR(foam_sink, 50.0 / kSurfaceStiffness, 5e-4);
  EXPECT_LT(ground_sink, 5e-4);
}

TEST(TerrainFoam, CrushableShareChoosesThatManyBlocks) {
  TestWorld w;
  FoamFieldSpec s = OneFoamBlock();
  s.rows = 4;
  s.cols = 3;
  s.crushable_share = 0.25;
  int crushable = 0;
  for (const BlockTruth& b : w.Build(TerrainSpec{.field = s}, 5).truth().blocks) crushable += b.crushable;
  EXPECT_EQ(crushable, 3);
}

}  // namespace
}  // namespace surefoot::sim
