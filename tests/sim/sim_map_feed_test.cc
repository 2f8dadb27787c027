// The simulated elevation map in the loop: ToControllerMap registers it with the controller's
// odometry; SimMapFeed (surefootd --hal sim) publishes a map per
// period in slices of rows, registered with the odometry it was given, skips sweeps without
// odometry and adds no allocation to the world's steps; the lock-step DaemonController
// registers the runner's maps with its own estimate once it has one.

#include "sim/sim_map_feed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tests/testing/counting_new.h"
#include "sim/daemon_controller.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim_test_util.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

using std::chrono::milliseconds;
using testing::Aliengo;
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

Scenario MissingPlanks() {
  return LoadScenario(SUREFOOT_SOURCE_DIR "/config/scenarios/planks_missing.yaml");
}

// The odometry of a controller that believes itself at the origin, 0.40 m up, at 50 s on its
// clock (which is not the world's: surefootd's is the monotonic clock).
bool OriginOdometry(Eigen::Isometry3d* X_WB, std::chrono::nanoseconds* now) {
  *X_WB = Eigen::Isometry3d::Identity();
  X_WB->translation() = Eigen::Vector3d(0.0, 0.0, 0.40);
  *now = std::chrono::seconds(50);
  return true;
}

TEST(ToControllerMap, RegistersTheMapWithTheControllersOdometry) {
  TestWorld w;
  PlankFieldSpec s = Planks();
  s.missing = {3};
  const Terrain& t = w.Build(TerrainSpec{.field = s}, 1);
  ElevationMapper mapper(t, ElevationMapSettings{}, 7);
  const Eigen::Isometry3d X_SimB = BaseAt(1.5, 0.0, 0.52);
  mapper.Update(milliseconds(200), X_SimB);
  // The controller believes itself 1.5 m back and 0.12 m lower (its odometry starts at the
  // origin, on the ground it stands on) and 1 cm to the left.
  const Eigen::Isometry3d X_WB = BaseAt(0.0, 0.01, 0.40);
  auto map = std::make_unique<terrain::ElevationMap>();
  ToControllerMap(mapper.map(), X_SimB, X_WB, 0.003, "odom", 12, map.get());
  EXPECT_EQ(map->frame_name(), "odom");
  EXPECT_EQ(map->sequence, 12u);
  EXPECT_EQ(map->stamp, milliseconds(200));
  EXPECT_EQ(map->rows, 100);
  EXPECT_EQ(map->cols, 100);
  EXPECT_NEAR(map->origin_x, mapper.map().origin_x - 1.5, 1e-12);
  EXPECT_NEAR(map->origin_y, mapper.map().origin_y + 0.01, 1e-12);
  // The planks at 0 in W, the missing plank's floor 12 cm below; variances the sensor's noise.
  const double plank = map->HeightAt(1.4 - 1.5, -0.12 + 0.01);
  const double hole = map->HeightAt(1.38 - 1.5, 0.12 + 0.01);
  EXPECT_NEAR(plank, 0.0, 5 * kSigma);
  EXPECT_NEAR(hole, -kTop, 5 * kSigma);
  int i = 0, j = 0;
  ASSERT_TRUE(map->FindCell(1.4 - 1.5, -0.12 + 0.01, &i, &j));
  EXPECT_FLOAT_EQ(static_cast<float>(map->variance(i, j)), static_cast<float>(kSigma * kSigma));
}

TEST(SimMapFeed, PublishesOneRegisteredMapPerPeriodInSlices) {
  const Scenario scenario = MissingPlanks();
  Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, scenario.start,
                 model::NominalStanceJoints(), 1);
  auto maps = std::make_unique<daemon::MapSource>();
  SimMapFeed feed(sim, scenario.elevation_map, 3, "odom", *maps, OriginOdometry);
  EXPECT_EQ(feed.rows_per_step(), 2);  // 100 rows over 80 of the 100 steps of a 10 Hz period
  // (No controller: the robot sinks onto the deck; the last sweep starts after step 901.)
  for (int step = 0; step < 901; ++step) sim.Step();
  const Eigen::Vector3d p_SimB = sim.robot().truth().X_WB.translation();
  for (int step = 901; step < 1000; ++step) sim.Step();  // 1 s in all
  EXPECT_EQ(feed.published(), 10u);
  EXPECT_EQ(maps->published(), 10u);
  const terrain::ElevationMap* map = maps->Latest();
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(map->frame_name(), "odom");
  EXPECT_EQ(map->sequence, 10u);
  // Started at 0.901 s of the world's time (the first step ends at 1 ms), completed 50 steps
  // later; stamped on the controller's clock, as the odometry gave it at the sweep's start.
  EXPECT_EQ(map->stamp, std::chrono::seconds(50));
  // Registered: the robot's true position then is the odometry's origin (to a cell: the grid
  // keeps the world's lattice), 0.40 m above W's z = 0; the deck 20 cm ahead lies as far below
  // the base in W as it did in the world.
  const double res = map->resolution;
  int i = 0, j = 0;
  ASSERT_TRUE(map->FindCell(0.0, 0.0, &i, &j));
  EXPECT_NEAR(map->CellX(i), 0.0, res);
  const double deck = sim.terrain().NominalHeightAt(p_SimB.x() + 0.2, p_SimB.y());
  EXPECT_NEAR(map->HeightAt(0.2, 0.0), 0.40 - (p_SimB.z() - deck), 0.015);
  EXPECT_NEAR(map->variance(i, j), 0.003 * 0.003, 1e-9);
}

TEST(SimMapFeed, SkipsSweepsWithoutOdometry) {
  const Scenario scenario = MissingPlanks();
  Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, scenario.start,
                 model::NominalStanceJoints(), 1);
  auto maps = std::make_unique<daemon::MapSource>();
  SimMapFeed feed(sim, scenario.elevation_map, 3, "odom", *maps,
                  [](Eigen::Isometry3d*, std::chrono::nanoseconds*) { return false; });
  for (int step = 0; step < 500; ++step) sim.Step();
  EXPECT_EQ(feed.published(), 0u);
  EXPECT_EQ(feed.skipped(), 5u);
  EXPECT_EQ(maps->Latest(), nullptr);
}

// ODE's hash space allocates in every collision pass (its dxHashSpace::collide builds vectors),
// so the feed's own share is measured against the same world stepped without it.
TEST(SimMapFeed, AddsNoAllocationToTheWorldsSteps) {
  const Scenario scenario = MissingPlanks();
  const auto allocations_of_500_steps = [&](bool with_feed) {
    Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, scenario.start,
                   model::NominalStanceJoints(), 1);
    auto maps = std::make_unique<daemon::MapSource>();
    std::unique_ptr<SimMapFeed> feed;
    if (with_feed) {
      feed = std::make_unique<SimMapFeed>(sim, scenario.elevation_map, 3, "odom", *maps,
                                          OriginOdometry);
    }
    for (int step = 0; step < 200; ++step) sim.Step();  // ODE's per-thread data, first maps
    const long before = g_news.load();
    for (int step = 0; step < 500; ++step) sim.Step();
    const long after = g_news.load();
    if (with_feed) {
      EXPECT_GE(feed->published(), 6u);
    }
    return after - before;
  };
  const long without = allocations_of_500_steps(false);
  const long with = allocations_of_500_steps(true);
  EXPECT_EQ(with, without);
}

TEST(DaemonControllerMaps, RegistersTheRunnersMapsWithItsEstimate) {
  const Scenario scenario = MissingPlanks();
  Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, scenario.start,
                 model::NominalStanceJoints(), 1);
  ScenarioWalk walk;
  walk.start = std::chrono::seconds(3);
  walk.use_map = true;
  DaemonController controller(Aliengo(), testing::RobotConfig(), testing::ControllerConfig(), 9.81,
                              daemon::DaemonConfig{}, walk);
  ElevationMapper mapper(sim.terrain(), scenario.elevation_map, 5);
  SimHardware& hw = sim.hardware();
  ASSERT_EQ(hw.Init(), hal::TransitionStatus::kOk);
  ASSERT_EQ(hw.Configure(), hal::TransitionStatus::kOk);
  hal::RobotState state;
  hal::RobotCommand command;
  hw.Read(&state);
  controller.Reset(state);
  ASSERT_EQ(hw.Activate(), hal::TransitionStatus::kOk);
  // No estimate before the WBC runs: the first map is dropped.
  mapper.Update(state.stamp, sim.robot().truth().X_WB);
  controller.ObserveElevationMap(mapper.map(), sim.robot().truth().X_WB, 0.003);
  EXPECT_EQ(controller.map_source().published(), 0u);
  for (int cycle = 0; cycle < 250 * 4; ++cycle) {  // stand up, then the walk starts at 3 s
    hw.Read(&state);
    if (mapper.Update(state.stamp, sim.robot().truth().X_WB)) {
      controller.ObserveElevationMap(mapper.map(), sim.robot().truth().X_WB, 0.003);
    }
    controller.Step(state.stamp, state, &command);
    hw.Write(command);
    for (int k = 0; k < 4; ++k) sim.Step();
  }
  ASSERT_TRUE(controller.state().estimate.valid);
  EXPECT_GT(controller.map_source().published(), 5u);
  const terrain::ElevationMap* map = controller.map_source().Latest();
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(map->frame_name(), "odom");
  // The map moved by the estimate's offset from the truth at its capture (within 5 ms of now):
  // the deck under the robot is at the estimate's feet, about 0 in W.
  const auto& p = controller.state().estimate.p_WB;
  EXPECT_NEAR(map->HeightAt(p[0], p[1] + 0.3), 0.0, 0.02);
}

}  // namespace
}  // namespace surefoot::sim
