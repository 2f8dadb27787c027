// What runs inside the simulation loop allocates nothing once built: Terrain::PreStep, the
// surface look-up of the near callback, CalcTruth into a sized record, ElevationMapper::Update,
// and the whole world step with the robot's every link in contact and its ground truth (legs
// touching and trapped beneath planks).
// Its own binary: it replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include "sim/elevation_map.h"
#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"
#include "tests/sim/welded_rig.h"
#include "tests/testing/counting_new.h"

namespace surefoot::sim {
namespace {

TEST(TerrainAllocation, PreStepSurfaceLookUpAndTruthAllocateNothing) {
  testing::TestWorld w;
  FoamFieldSpec foam;
  foam.crushable_share = 1.0;
  const Terrain& t = w.Build(TerrainSpec{.field = foam}, 1);
  Terrain& terrain = w.terrain();
  TerrainTruth truth = t.truth();  // sized here
  w.AddBox(30.0, 0.1, 1.125, 0.0, 0.15);  // 294 N on block 1 (row 0, middle): it breaks
  long allocations = 0;
  int surfaces = 0;
  for (int k = 0; k < 500; ++k) {
    const long before = g_news.load();
    terrain.PreStep(testing::kDt);
    for (dGeomID g : t.geoms()) surfaces += t.FindSurface(g) != nullptr ? 1 : 0;
    terrain.CalcTruth(&truth);
    allocations += g_news.load() - before;
    w.StepWorldOnly();
  }
  EXPECT_TRUE(truth.blocks[1].broken);
  EXPECT_EQ(surfaces, 500 * static_cast<int>(t.geoms().size()));
  EXPECT_EQ(allocations, 0);
}

TEST(TerrainAllocation, ElevationMapUpdateAllocatesNothing) {
  testing::TestWorld w;
  PlankFieldSpec planks;
  planks.missing = {2};
  const Terrain& t = w.Build(TerrainSpec{.field = planks}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{}, 7);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(1.5, 0.0, 0.52);
  const long before = g_news.load();
  int updates = 0;
  for (int k = 0; k < 5; ++k) {
    X_WB.translation().x() += 0.05;
    updates += mapper.Update(std::chrono::milliseconds(100 * k), X_WB) ? 1 : 0;
  }
  const long after = g_news.load();
  EXPECT_EQ(updates, 5);
  EXPECT_EQ(after - before, 0);
}

// The world step (terrain springs, collision of every robot link, the solver, contact records,
// the robot's truth with its plank-beneath tests) with a leg trapped beneath a plank.
TEST(TerrainAllocation, WorldStepWithLegsAgainstPlanksAllocatesNothing) {
  testing::WeldedRig rig;
  const auto [X_WB, q] = testing::PoseWithFootAt(0, model::Vector3(0.8, 0.6, -1.2),
                                                 testing::kRowStartX + 0.125, -0.16, 0.045);
  rig.Place(X_WB, q);
  rig.Hold(0, 1.0);  // the FR leg pressed up beneath plank 0
  rig.Step(500);
  const long before = g_news.load();
  int trapped = 0;
  int contacts = 0;
  for (int k = 0; k < 500; ++k) {
    rig.Step(1);
    trapped += rig.truth().plank_on_leg[0].plank >= 0 ? 1 : 0;
    contacts += rig.sim().world().num_contacts();
  }
  const long after = g_news.load();
  EXPECT_GT(trapped, 450);  // the pressing contact flickers now and then at 1 kHz
  EXPECT_GT(contacts, 500);
  EXPECT_EQ(after - before, 0);
}

}  // namespace
}  // namespace surefoot::sim
