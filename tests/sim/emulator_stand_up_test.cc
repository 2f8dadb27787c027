// The daemon's stand-up (sim/daemon_controller.h, lock-step) from where the motor-bus emulator lays
// the robot: placed in PowerOnPose, motors damping, it settles onto its belly with its hips splayed
// and its calves at their stops. The stand-up must end upright at the stand height, at the
// configured pace and when the physics sees it slower: a joint-space move straight from the splayed
// pose to the stance tipped the robot over at either pace (the HIL test's robot on its back).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "model/algorithms.h"
#include "sim/can_emulator.h"
#include "sim/daemon_controller.h"
#include "sim/simulation.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

using std::chrono::nanoseconds;
using testing::Aliengo;

struct Outcome {
  double height_m;
  double tilt_deg;
};

// Lays the robot down as the emulator does, then runs the daemon's controller at 250 Hz of its own
// clock for 6 s; `slowdown` simulated seconds pass per second of the controller's clock.
Outcome StandUpFromTheEmulatorsStart(double slowdown) {
  Simulation sim(Aliengo(), DefaultSimConfig(), TerrainSpec{}, StartPose{}, PowerOnPose(), 1);
  SimHardware& hardware = sim.hardware();
  EXPECT_EQ(hardware.Init(), hal::TransitionStatus::kOk);
  EXPECT_EQ(hardware.Configure(), hal::TransitionStatus::kOk);
  EXPECT_EQ(hardware.Activate(), hal::TransitionStatus::kOk);
  hal::RobotCommand command{};
  for (hal::JointCommand& joint : command.joints) joint.mode = hal::CommandMode::kDamping;
  hardware.Write(command);
  sim.AdvanceTo(std::chrono::milliseconds(1500));
  hal::RobotState state;
  hardware.Read(&state);
  EXPECT_GT(std::abs(state.joints[0].position), 0.3) << "the hips splay as the robot settles";

  DaemonController controller(Aliengo(), testing::RobotConfig(), testing::ControllerConfig(), 9.81);
  controller.Reset(state);
  const nanoseconds t0 = sim.world().time();
  const auto period = nanoseconds(static_cast<std::int64_t>(4e6 * slowdown));
  for (int cycle = 0; cycle < 1500; ++cycle) {
    hardware.Read(&state);
    controller.Step(std::chrono::milliseconds(4) * cycle, state, &command);
    hardware.Write(command);
    sim.AdvanceTo(t0 + period * (cycle + 1));
  }
  EXPECT_EQ(controller.state().mode, daemon::ControlMode::kStanding);
  const RobotTruth& truth = sim.robot().truth();
  return {truth.X_WB.translation().z(),
          std::acos(std::clamp(truth.X_WB.linear()(2, 2), -1.0, 1.0)) * 180.0 / std::numbers::pi};
}

double StandHeight() {
  return model::CalcStandingHeight(Aliengo(), model::Vector12(testing::RobotConfig().nominal_stance.data()));
}

TEST(EmulatorStandUpTest, EndsUprightAtTheStandHeight) {
  const Outcome outcome = StandUpFromTheEmulatorsStart(1.0);
  EXPECT_LT(outcome.tilt_deg, 2.0);
  EXPECT_NEAR(outcome.height_m, StandHeight(), 0.01);
}

TEST(EmulatorStandUpTest, EndsUprightWhenThePhysicsSeesItTwiceAsSlow) {
  const Outcome outcome = StandUpFromTheEmulatorsStart(2.0);
  EXPECT_LT(outcome.tilt_deg, 2.0);
  EXPECT_NEAR(outcome.height_m, StandHeight(), 0.01);
}

}  // namespace
}  // namespace surefoot::sim
