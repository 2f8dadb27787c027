// The ODE robot against the model it is built from: kinematics, masses, joint read-back, and the
// drop test of issue 3 (at rest, the summed contact forces carry m g).

#include "sim/robot_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "model/algorithms.h"
#include "sim/daemon_controller.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

using testing::Aliengo;

model::Vector12 RandomJoints(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> hip(-0.8, 0.8), thigh(-0.4, 2.0), calf(-2.6, -0.8);
  model::Vector12 q;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    q[3 * leg] = hip(*rng);
    q[3 * leg + 1] = thigh(*rng);
    q[3 * leg + 2] = calf(*rng);
  }
  return q;
}

model::Isometry3 RandomPose(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  model::Isometry3 X = model::Isometry3::Identity();
  X.linear() = Eigen::Quaterniond(1.0, 0.3 * u(*rng), 0.3 * u(*rng), u(*rng))
                   .normalized()
                   .toRotationMatrix();
  X.translation() = model::Vector3(u(*rng), u(*rng), 1.0 + 0.2 * u(*rng));
  return X;
}

TEST(RobotSimTest, FeetSitWhereTheModelsKinematicsPutsThem) {
  World world(WorldConfig{}, 1);
  RobotSim robot(Aliengo(), &world);
  model::RobotData data(Aliengo());
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    model::Configuration config{RandomPose(&rng), RandomJoints(&rng)};
    robot.Place(config.X_WB, config.q);
    model::CalcForwardKinematics(Aliengo(), config, &data);
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      EXPECT_LT((robot.truth().p_WF[leg] - data.p_WF[leg]).norm(), 1e-9) << "leg " << leg;
    }
  }
}

TEST(RobotSimTest, ReadsBackThePlacedBasePoseAndJointAngles) {
  World world(WorldConfig{}, 1);
  RobotSim robot(Aliengo(), &world);
  std::mt19937_64 rng(8);
  const model::Isometry3 X_WB = RandomPose(&rng);
  const model::Vector12 q = RandomJoints(&rng);
  robot.Place(X_WB, q);
  world.Step();  // read-back goes through ODE's hinge angles, not the placed values
  EXPECT_LT((robot.truth().X_WB.translation() - X_WB.translation()).norm(), 1e-4);
  EXPECT_LT((robot.truth().X_WB.linear() - X_WB.linear()).norm(), 1e-3);
  EXPECT_LT((robot.truth().q - q).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(RobotSimTest, BodyMassesSumToTheUrdfTotal) {
  World world(WorldConfig{}, 1);
  RobotSim robot(Aliengo(), &world);
  double sum = 0.0;
  for (int i = 0; i < model::kNumBodies; ++i) {
    dMass mass;
    dBodyGetMass(robot.body(i), &mass);
    sum += mass.mass;
  }
  EXPECT_NEAR(sum, Aliengo().total_mass(), 1e-9);
}

TEST(RobotSimTest, JointAngleStaysContinuousPastPi) {
  WorldConfig no_gravity;
  no_gravity.gravity_mps2 = 0.0;
  World world(no_gravity, 1);
  RobotSim robot(Aliengo(), &world);
  model::Vector12 q = model::NominalStanceJoints();
  q[1] = 2.9;  // FR thigh, whose range (to 3.927 rad) passes ODE's +-pi wrap
  robot.Place(model::Isometry3::Identity(), q);
  model::Vector12 tau = model::Vector12::Zero();
  tau[1] = 0.5;
  const int hook = world.AddPreStepHook([&](double) { robot.AddJointTorques(tau); });
  double previous = robot.truth().q[1];
  double largest_jump = 0.0;
  while (robot.truth().q[1] < 3.6 && world.time() < std::chrono::seconds(5)) {
    world.Step();
    largest_jump = std::max(largest_jump, std::abs(robot.truth().q[1] - previous));
    previous = robot.truth().q[1];
  }
  world.RemoveHook(hook);
  EXPECT_GE(robot.truth().q[1], 3.6);
  EXPECT_LT(largest_jump, 0.05);
}

// Issue 3: a robot dropped onto flat ground comes to rest with the summed contact forces equal to
// m g within 2 %. The robot holds its stance with the stand controller while it falls 10 cm.
// The robot on flat ground held by the stand-up controller (DaemonController), stepped in
// control cycles of 4 ms (four physics steps each).
struct StandingRig {
  StandingRig(std::uint64_t seed, const SimConfig& config, double drop_height_m,
              const config::ControllerConfig& stand)
      : rig(seed, config, model::NominalStanceJoints(), drop_height_m),
        controller(Aliengo(), testing::RobotConfig(), stand, 9.81) {
    EXPECT_EQ(rig.hardware.Init(), hal::TransitionStatus::kOk);
    EXPECT_EQ(rig.hardware.Configure(), hal::TransitionStatus::kOk);
    EXPECT_EQ(rig.hardware.Activate(), hal::TransitionStatus::kOk);
    rig.hardware.Read(&state);
    controller.Reset(state);
  }
  /// `cycles` control cycles; `after_physics_step(cycle)` after each physics step.
  template <typename Hook>
  void Run(int cycles, Hook after_physics_step) {
    for (int cycle = 0; cycle < cycles; ++cycle) {
      rig.hardware.Read(&state);
      controller.Step(state.stamp, state, &command);
      rig.hardware.Write(command);
      for (int k = 0; k < 4; ++k) {
        rig.world.Step();
        after_physics_step(cycle);
      }
    }
  }

  testing::FlatGroundRig rig;
  DaemonController controller;
  hal::RobotState state;
  hal::RobotCommand command;
};

TEST(RobotSimTest, DroppedRobotComesToRestCarriedByItsWeight) {
  config::ControllerConfig stand = testing::ControllerConfig();
  stand.stand_up.kp = 100.0;
  stand.stand_up.kd = 3.0;
  StandingRig standing(3, DefaultSimConfig(), 0.10, stand);
  testing::FlatGroundRig& rig = standing.rig;
  const double weight = rig.robot.total_mass() * rig.world.config().gravity_mps2;
  double sum_fz = 0.0;
  int samples = 0;
  double max_speed = 0.0;
  standing.Run(1000, [&](int cycle) {  // 4 s at 250 Hz
    if (cycle < 750) return;           // the last second: at rest
    const RobotTruth& truth = rig.robot.truth();
    double fz = truth.f_WTrunk.z();
    for (const auto& f : truth.f_WF) fz += f.z();
    sum_fz += fz;
    ++samples;
    max_speed = std::max(max_speed, truth.v_WB.norm());
  });
  const double mean_fz = sum_fz / samples;
  std::printf("drop test: mean summed contact force %.3f N, m g %.3f N, error %.3f %%\n", mean_fz,
              weight, 100.0 * (mean_fz - weight) / weight);
  EXPECT_LT(max_speed, 0.01);
  EXPECT_EQ(rig.robot.truth().trunk_contacts, 0);
  EXPECT_NEAR(mean_fz, weight, 0.02 * weight);
}

// A robot standing still stays where it stands: friction holds the feet. ODE's iterative
// dWorldQuickStep leaves friction unconverged at 20 iterations: in this stand (the stand-up
// controller) the feet crept up to 1.5 mm in 20 s; under the WBC's stand (surefoot-sim run
// --controller wbc) 10 mm in 50 s sideways (3 mm at 50 iterations, 2 mm at 100), and 1-2 cm in
// every turn of the probing walk, with lateral forces of a few newtons against a friction limit
// of 30 N. The exact dWorldStep that config/sim.yaml uses: 0.00 mm here, 0.8 mm in 50 s there.
TEST(RobotSimTest, AStandingRobotsFeetDoNotCreep) {
  StandingRig standing(4, LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"), 0.0,
                       testing::ControllerConfig());
  testing::FlatGroundRig& rig = standing.rig;
  constexpr int kSettle = 1000;  // 4 s at 250 Hz: stood up and at rest
  standing.Run(kSettle, [](int) {});
  const std::array<model::Vector3, model::kNumLegs> settled = rig.robot.truth().p_WF;
  standing.Run(5000, [](int) {});  // then 20 s
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    const double creep = (rig.robot.truth().p_WF[l] - settled[l]).head<2>().norm();
    std::printf("leg %d: %.2f mm in 20 s\n", leg, 1e3 * creep);
    EXPECT_LT(creep, 0.0005) << "leg " << leg;
  }
}

}  // namespace
}  // namespace surefoot::sim
