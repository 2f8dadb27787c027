#pragma once
// Shared fixtures of the sim tests: the shipped model and configuration, a world with flat ground,
// the robot and its hardware.

#include <memory>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "sim/robot_sim.h"
#include "sim/sim_config.h"
#include "sim/sim_hardware.h"
#include "sim/world.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"

namespace surefoot::sim::testing {

using surefoot::testing::Aliengo;
inline const config::RobotConfig& RobotConfig() { return surefoot::testing::ShippedRobotConfig(); }
inline const config::ControllerConfig& ControllerConfig() {
  return surefoot::testing::ShippedControllerConfig();
}

/// World with the plane z = 0, the robot standing on it at `q` (feet just touching), and its
/// SimHardware, initialised and configured (not active).
struct FlatGroundRig {
  explicit FlatGroundRig(std::uint64_t seed = 1, const SimConfig& config = DefaultSimConfig(),
                         const model::Vector12& q = model::NominalStanceJoints(),
                         double drop_height_m = 0.0)
      : world(config.world, seed),
        robot(Aliengo(), &world),
        hardware(MakeSimHardwareConfig(config, Aliengo()), &world, &robot, seed) {
    world.AddGroundPlane(0.0);
    model::Isometry3 X_WB = model::Isometry3::Identity();
    X_WB.translation().z() = model::CalcStandingHeight(Aliengo(), q) + drop_height_m;
    robot.Place(X_WB, q);
  }

  /// Steps the world for `seconds` of simulated time.
  void Run(double seconds) {
    const auto steps = static_cast<long>(seconds / world.dt() + 0.5);
    for (long i = 0; i < steps; ++i) world.Step();
  }

  World world;
  RobotSim robot;
  SimHardware hardware;
};

}  // namespace surefoot::sim::testing
