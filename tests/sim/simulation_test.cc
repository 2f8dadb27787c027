// The assembled Simulation: the robot stands on the scenario's terrain, and its feet load the
// terrain's mechanics (the plank springs) through the world's contacts.

#include "sim/simulation.h"

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "sim/scenario.h"
#include "sim/stand_controller.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

using testing::Aliengo;

// Stands the robot for `seconds` with the stand controller; returns the terrain's truth.
TerrainTruth Stand(Simulation* sim, double seconds) {
  StandController controller(Aliengo(), config::StandUpConfig{}, model::NominalStanceJoints());
  SimHardware& hw = sim->hardware();
  EXPECT_EQ(hw.Init(), hal::TransitionStatus::kOk);
  EXPECT_EQ(hw.Configure(), hal::TransitionStatus::kOk);
  hal::RobotState state;
  hal::RobotCommand command;
  hw.Read(&state);
  controller.Reset(state);
  EXPECT_EQ(hw.Activate(), hal::TransitionStatus::kOk);
  for (int cycle = 0; cycle < static_cast<int>(seconds * 250.0); ++cycle) {
    hw.Read(&state);
    controller.Step(state.stamp, state, &command);
    hw.Write(command);
    for (int k = 0; k < 4; ++k) sim->Step();
  }
  return sim->terrain().truth();
}

TEST(SimulationTest, StartsStandingOnTheDeckOfThePlankField) {
  const Scenario scenario = LoadScenario(SUREFOOT_SOURCE_DIR "/config/scenarios/planks.yaml");
  Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, scenario.start,
                 model::NominalStanceJoints(), 1);
  const double deck = sim.terrain().NominalHeightAt(scenario.start.x, scenario.start.y);
  const double standing = model::CalcStandingHeight(Aliengo(), model::NominalStanceJoints());
  EXPECT_GT(deck, 0.1);
  EXPECT_NEAR(sim.robot().truth().X_WB.translation().z(), deck + standing, 1e-9);
  const TerrainTruth truth = Stand(&sim, 2.0);
  EXPECT_NEAR(sim.robot().truth().X_WB.translation().z(), deck + standing, 0.002);
  EXPECT_EQ(truth.tilted_planks, 0);
}

TEST(SimulationTest, FeetOnWeaklyPreloadedPlanksTiltThem) {
  Scenario scenario = LoadScenario(SUREFOOT_SOURCE_DIR "/config/scenarios/planks.yaml");
  auto& planks = std::get<PlankFieldSpec>(scenario.terrain.field);
  planks.spring_preload = Range{20.0, 20.0};  // a quarter of the robot's weight overcomes it
  StartPose on_the_field = scenario.start;
  on_the_field.x = 1.5;  // feet on rows 1 and 2, outboard of the beam
  Simulation sim(Aliengo(), DefaultSimConfig(), scenario.terrain, on_the_field,
                 model::NominalStanceJoints(), 1);
  const TerrainTruth truth = Stand(&sim, 2.0);
  EXPECT_GE(truth.tilted_planks, 1);
}

}  // namespace
}  // namespace surefoot::sim
