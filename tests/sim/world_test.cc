// The World: soft contacts with the stiffness asked for, contact feedback, collision filtering,
// step hooks, and refusal of bad settings.

#include "sim/world.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

namespace surefoot::sim {
namespace {

// A sphere of `mass` kg and radius 5 cm resting its bottom on z = 0, as a robot geom.
struct Ball {
  Ball(World* world, double mass, double z) {
    body = dBodyCreate(world->ode_world());
    dMass m;
    dMassSetSphereTotal(&m, mass, 0.05);
    dBodySetMass(body, &m);
    dBodySetPosition(body, 0.0, 0.0, z);
    geom = dCreateSphere(world->space(), 0.05);
    dGeomSetBody(geom, body);
    dGeomSetCategoryBits(geom, kRobotCategory);
    dGeomSetCollideBits(geom, ~kRobotCategory);
  }
  dBodyID body;
  dGeomID geom;
};

void RunFor(World* world, double seconds) {
  const auto steps = static_cast<int>(seconds / world->dt() + 0.5);
  for (int i = 0; i < steps; ++i) world->Step();
}

TEST(WorldTest, SoftContactSinksByWeightOverStiffness) {
  WorldConfig config;
  config.contact.stiffness_n_per_m = 5e4;
  World world(config, 1);
  world.AddGroundPlane(0.0);
  Ball ball(&world, 10.0, 0.05);
  RunFor(&world, 2.0);
  const double sink = 0.05 - dBodyGetPosition(ball.body)[2];
  EXPECT_NEAR(sink, 10.0 * 9.81 / 5e4, 0.03 * 10.0 * 9.81 / 5e4);
}

TEST(WorldTest, FeedbackOfATrackedGeomCarriesItsWeight) {
  World world(WorldConfig{}, 1);
  world.AddGroundPlane(0.0);
  Ball ball(&world, 4.0, 0.05);
  const int tracked = world.TrackContacts(ball.geom);
  RunFor(&world, 1.0);
  EXPECT_EQ(world.contact_count(tracked), 1);
  EXPECT_NEAR(world.contact_force(tracked).z(), 4.0 * 9.81, 1e-3 * 4.0 * 9.81);
  EXPECT_NEAR(world.contact_force(tracked).head<2>().norm(), 0.0, 1e-6);
}

TEST(WorldTest, RobotGeomsDoNotCollideWithEachOther) {
  WorldConfig no_gravity;
  no_gravity.gravity_mps2 = 0.0;
  World world(no_gravity, 1);
  Ball a(&world, 1.0, 1.0);
  Ball b(&world, 1.0, 1.02);  // overlapping
  world.Step();
  EXPECT_EQ(world.num_contacts(), 0);
}

TEST(WorldTest, TerrainGeomsCollideWithEachOther) {
  World world(WorldConfig{}, 1);
  world.AddGroundPlane(0.0);
  dBodyID body = dBodyCreate(world.ode_world());
  dMass m;
  dMassSetBoxTotal(&m, 1.0, 0.1, 0.1, 0.1);
  dBodySetMass(body, &m);
  dBodySetPosition(body, 0.0, 0.0, 0.049);
  dGeomID box = dCreateBox(world.space(), 0.1, 0.1, 0.1);  // ODE's default bits: terrain
  dGeomSetBody(box, body);
  world.Step();
  EXPECT_GT(world.num_contacts(), 0);
}

TEST(WorldTest, SurfaceFunctionSetsTheFriction) {
  World world(WorldConfig{}, 1);
  world.AddGroundPlane(0.0);
  Ball ball(&world, 1.0, 0.05);
  dBodySetLinearVel(ball.body, 1.0, 0.0, 0.0);
  dBodySetMaxAngularSpeed(ball.body, 0.0);  // slides, does not roll
  world.SetSurfaceFunction([](dGeomID, dGeomID, bool robot_pair, int, dSurfaceParameters* s) {
    if (robot_pair) s->mu = 0.0;
  });
  RunFor(&world, 0.2);
  EXPECT_NEAR(dBodyGetLinearVel(ball.body)[0], 1.0, 1e-3);
}

TEST(WorldTest, HooksRunInOrderAroundTheStepUntilRemoved) {
  World world(WorldConfig{}, 1);
  std::vector<std::string> calls;
  const int pre = world.AddPreStepHook([&](double) { calls.push_back("pre"); });
  world.AddPostStepHook([&](double dt) { calls.push_back("post " + std::to_string(dt)); });
  world.Step();
  world.RemoveHook(pre);
  world.Step();
  EXPECT_EQ(calls, (std::vector<std::string>{"pre", "post 0.001000", "post 0.001000"}));
  EXPECT_EQ(world.time(), std::chrono::milliseconds(2));
}

TEST(WorldTest, StepsOnAnotherThreadThanTheOneThatBuiltIt) {
  World world(WorldConfig{}, 1);
  world.AddGroundPlane(0.0);
  Ball ball(&world, 2.0, 0.05);
  const int tracked = world.TrackContacts(ball.geom);
  std::thread stepper([&world] { RunFor(&world, 0.5); });
  stepper.join();
  EXPECT_NEAR(world.contact_force(tracked).z(), 2.0 * 9.81, 1e-2);
}

TEST(WorldTest, RefusesSolverIterationsOutOfRange) {
  WorldConfig config;
  config.solver_iterations = 0;
  try {
    World world(config, 1);
    FAIL() << "accepted 0 iterations";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "sim world config: solver_iterations = 0 is out of range (allowed 1 .. 1000)");
  }
}

TEST(WorldTest, MakeSurfaceGivesErpAndCfmOfTheSpringDamper) {
  const dSurfaceParameters s = MakeSurface(ContactParams{0.7, 1e5, 2e3}, 1e-3);
  EXPECT_DOUBLE_EQ(s.mu, 0.7);
  EXPECT_DOUBLE_EQ(s.soft_erp, 100.0 / 2100.0);
  EXPECT_DOUBLE_EQ(s.soft_cfm, 1.0 / 2100.0);
  EXPECT_EQ(s.mode, dContactApprox1 | dContactSoftERP | dContactSoftCFM);
}

}  // namespace
}  // namespace surefoot::sim
