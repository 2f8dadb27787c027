// The tilting-plank platform: a load over the beam holds, a foot load on the far part tilts the
// plank, the collapse limit follows the lever, missing planks are absent.
#include <gtest/gtest.h>

#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using testing::TestWorld;

constexpr double kFootLoad = 100.0;  // N, about a crawling Aliengo's foot
constexpr double kG = 9.81;

// One row, no decks, fixed springs: the numbers below follow from these.
PlankFieldSpec OneRow() {
  PlankFieldSpec s;
  s.start_x = {1.0, 1.0};
  s.rows = 1;
  s.spring_stiffness = {1000.0, 1000.0};
  s.spring_preload = {45.0, 45.0};
  s.deck.length_before = 0.0;
  s.deck.length_after = 0.0;
  return s;
}

// Centre x of row 0 and the plank top of OneRow().
constexpr double kRowX = 1.0 + 0.125;
constexpr double kTop = 0.12;

// A small heavy box (a foot's footprint) resting on the left plank (index 1) at lateral y; the
// plank's largest tilt after a second.
double MaxTiltUnderLoadAt(double y) {
  TestWorld w;
  w.Build(TerrainSpec{.field = OneRow()}, 1);
  w.AddBox(kFootLoad / kG, 0.04, kRowX, y, kTop + 0.02);
  w.Run(1.0);
  const TerrainTruth truth = w.terrain().truth();
  EXPECT_EQ(truth.planks.size(), 2u);
  EXPECT_EQ(truth.planks[1].index, 1);
  return truth.planks[1].max_tilt;
}

TEST(TerrainPlanks, LoadOverTheBeamHolds) {
  // y = 0.03 lies over the beam (|y| < 0.05): the beam carries it, whatever the spring.
  EXPECT_LT(MaxTiltUnderLoadAt(0.03), 0.005);
}

TEST(TerrainPlanks, LoadInsideTheCollapseLimitHolds) {
  // 5 cm outboard of the hinge: 100 N x 0.05 m = 5 N m, below the preload moment
  // 45 N x 0.1525 m = 6.9 N m, so the spring still holds the plank level.
  EXPECT_LT(MaxTiltUnderLoadAt(0.10), 0.005);
}

TEST(TerrainPlanks, FootLoadOnTheFarPartTilts) {
  // 12 cm outboard: 12 N m exceeds the preload moment; theory (12 - 6.9) / (1000 x 0.1525^2)
  // = 0.22 rad, well beyond a few degrees.
  EXPECT_GT(MaxTiltUnderLoadAt(0.17), 0.10);
}

TEST(TerrainPlanks, SettledTiltFollowsTheLeverLaw) {
  // Damped to settle within a second. Load 100 N at the box centre d = 0.125 m outboard of the
  // hinge, spring lever L = 0.1525 m: theta = (F d + plank weight moment - preload L) / (k L^2)
  // = (12.5 + 0.31 - 6.86) / 23.3 = 0.256 rad; the box creeps outboard by up to 7 mm as the
  // plank tilts (0.284 rad at d = 0.132 m): the band holds both.
  TestWorld w;
  PlankFieldSpec s = OneRow();
  s.spring_damping = {150.0, 150.0};
  w.Build(TerrainSpec{.field = s}, 1);
  w.AddBox(kFootLoad / kG, 0.04, kRowX, -0.175, kTop + 0.02);
  w.Run(2.0);
  const double tilt = w.terrain().truth().planks[0].tilt;
  EXPECT_GT(tilt, 0.24);
  EXPECT_LT(tilt, 0.30);
}

TEST(TerrainPlanks, TiltedPlankSpringsBackAndStaysReported) {
  TestWorld w;
  w.Build(TerrainSpec{.field = OneRow()}, 1);
  dBodyID foot = w.AddBox(kFootLoad / kG, 0.04, kRowX, -0.17, kTop + 0.02);
  w.Run(0.3);
  EXPECT_GT(w.terrain().truth().planks[0].tilt, 0.10);
  // Lift the load away: the spring brings the plank back to level; the record stays.
  dBodySetPosition(foot, kRowX, -0.17, kTop + 0.5);
  dBodySetLinearVel(foot, 0.0, 0.0, 0.0);
  dBodySetGravityMode(foot, 0);
  w.Run(0.5);
  const TerrainTruth truth = w.terrain().truth();
  EXPECT_LT(truth.planks[0].tilt, 0.005);
  EXPECT_TRUE(truth.planks[0].tilted);
  EXPECT_FALSE(truth.planks[1].tilted);
  EXPECT_EQ(truth.tilted_planks, 1);
}

TEST(TerrainPlanks, PointBelowAPlankIsUnderIt) {
  TestWorld w;
  const Terrain& t = w.Build(TerrainSpec{.field = OneRow()}, 1);
  EXPECT_TRUE(t.IsUnderPlank({kRowX, 0.15, 0.05}));
  EXPECT_FALSE(t.IsUnderPlank({kRowX, 0.15, kTop + 0.03}));   // standing on it
  EXPECT_FALSE(t.IsUnderPlank({kRowX, 0.30, 0.05}));          // beside the platform
}

TEST(TerrainPlanks, MissingPlanksAreNotBuilt) {
  TestWorld w;
  PlankFieldSpec s = OneRow();
  s.rows = 4;
  s.missing = {3, 4};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  const TerrainTruth truth = t.truth();
  EXPECT_EQ(truth.planks.size(), 6u);
  EXPECT_EQ(truth.missing_planks, (std::vector<int>{3, 4}));
  // Plank 3 is row 1, left: its outer part is open down to the ground, its inner part shows the
  // beam; plank 2 beside it is there.
  const double row1_x = 1.0 + 0.255 + 0.125;
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(row1_x, 0.15), 0.0);
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(row1_x, 0.03), kTop - 0.018);
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(row1_x, -0.15), kTop);
}

TEST(TerrainPlanks, MissingShareRemovesThatManyPlanks) {
  TestWorld w;
  PlankFieldSpec s = OneRow();
  s.rows = 4;
  s.missing = {0};
  s.missing_share = 0.5;  // of the 7 others: round(3.5) = 4
  const TerrainTruth truth = w.Build(TerrainSpec{.field = s}, 7).truth();
  EXPECT_EQ(truth.missing_planks.size(), 5u);
  EXPECT_EQ(truth.missing_planks.front(), 0);
  EXPECT_EQ(truth.planks.size(), 3u);
}

TEST(TerrainPlanks, SpaceOffersNoPairAmongPlanksBeamAndDecks) {
  // Their contacts would fight the hinges: the collide bits must filter every such pair before
  // the near callback sees it (planks touch the beam and, across the gaps' bounding boxes, each
  // other and the decks).
  TestWorld w;
  PlankFieldSpec s = OneRow();
  s.rows = 4;
  s.gap = 0.0;
  s.deck = DeckSpec{};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 3);
  struct Count {
    const Terrain* terrain;
    int pairs = 0;
  } count{&t};
  dSpaceCollide(w.space(), &count, [](void* data, dGeomID a, dGeomID b) {
    auto* c = static_cast<Count*>(data);
    if (c->terrain->IsTerrainGeom(a) && c->terrain->IsTerrainGeom(b)) ++c->pairs;
  });
  EXPECT_EQ(count.pairs, 0);
}

}  // namespace
}  // namespace surefoot::sim
