// Walking through the daemon's own parts, in lock-step with the simulator (sim::DaemonController:
// RtCycle with the WBC, Locomotion with the crawl MPC on the planning slot, the Sequencer on the
// supervisor slot): an operator's walk command crawls the robot forward stride after stride, a
// stop ends it standing, and a walk whose MPC never answers falls back to the WBC's stand.
// Ground truth judges; the controller never sees it. Seeded.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "daemon/command_validator.h"
#include "daemon/daemon_config.h"
#include "daemon/rt_cycle.h"
#include "model/algorithms.h"
#include "sim/daemon_controller.h"
#include "sim/simulation.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::daemon {
namespace {

using std::chrono::nanoseconds;

using sim::testing::Aliengo;

double TiltDeg(const model::Matrix3& R_WB) {
  return std::acos(std::clamp(R_WB(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
}

class WalkDaemonTest : public ::testing::Test {
 protected:
  /// `walk`: a scenario's walk for the controller to command by itself.
  explicit WalkDaemonTest(std::optional<sim::ScenarioWalk> walk = std::nullopt)
      : robot_(config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml")),
        controller_config_(
            config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml")),
        simulation_(Aliengo(), sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                    sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 17),
        controller_(Aliengo(), robot_, controller_config_, 9.81, DaemonConfig{}, walk) {
    simulation_.hardware().Init();
    simulation_.hardware().Configure();
    simulation_.hardware().Activate();
    simulation_.hardware().Read(&measured_);
    controller_.Reset(measured_);
  }

  // One rt cycle (read, step, write) and the four physics steps after it; tracks the worst tilt.
  const DaemonState& Cycle() {
    simulation_.hardware().Read(&measured_);
    controller_.Step(measured_.stamp, measured_, &command_);
    simulation_.hardware().Write(command_);
    for (int i = 0; i < 4; ++i) simulation_.Step();
    worst_tilt_deg_ = std::max(worst_tilt_deg_, TiltDeg(truth().X_WB.linear()));
    return controller_.state();
  }

  template <typename Predicate>
  bool RunUntil(Predicate done, double seconds) {
    for (long i = 0; i < std::lround(seconds * 250.0); ++i) {
      if (done(Cycle())) return true;
    }
    return false;
  }

  bool RunUntilMode(ControlMode mode, double seconds) {
    return RunUntil([mode](const DaemonState& s) { return s.mode == mode; }, seconds);
  }

  void Command(CommandKind kind, double dx = 1.0, double dy = 0.0) {
    ValidatedCommand command;
    command.kind = kind;
    command.walk.probe = false;
    command.walk.direction_B = {dx, dy};
    controller_.Command(command);
  }

  const sim::RobotTruth& truth() const { return simulation_.robot().truth(); }

  config::RobotConfig robot_;
  config::ControllerConfig controller_config_;
  sim::Simulation simulation_;
  sim::DaemonController controller_;
  hal::RobotState measured_;
  hal::RobotCommand command_;
  double worst_tilt_deg_ = 0.0;
};

TEST_F(WalkDaemonTest, WalkCommandCrawlsForwardStrideAfterStrideAndStopEndsStanding) {
  ASSERT_TRUE(RunUntilMode(ControlMode::kStanding, 5.0));
  RunUntil([](const DaemonState&) { return false; }, 0.5);
  const model::Vector3 start = truth().X_WB.translation();
  const double stride_s = controller_config_.gait.stride_duration_s;
  const double target_m = controller_config_.gait.target_distance_m;
  Command(CommandKind::kWalk);
  ASSERT_TRUE(RunUntilMode(ControlMode::kWalking, 0.5));
  // Three strides, walking throughout, every cycle on an MPC solution once the first arrived.
  const int strides = 3;
  double worst_height_error = 0.0;
  for (long i = 0; i < std::lround(strides * stride_s * 250.0); ++i) {
    const DaemonState& state = Cycle();
    ASSERT_EQ(state.mode, ControlMode::kWalking) << "at " << static_cast<double>(i) / 250.0 << " s of walking";
    ASSERT_EQ(state.walk.fallbacks, 0u);
    if (i > 25) {
      ASSERT_GT(state.walk.tracked_solution, 0u);
    }
    worst_height_error = std::max(
        worst_height_error,
        std::abs(truth().X_WB.translation().z() - controller_config_.gait.nominal_height_m));
  }
  const model::Vector3 moved = truth().X_WB.translation() - start;
  std::printf("walk: %d strides of %.1f s: base moved (%.3f, %.3f) m (target %.3f m forward), "
              "height error max %.1f mm, tilt max %.1f deg\n",
              strides, stride_s, moved.x(), moved.y(), strides * target_m,
              1e3 * worst_height_error, worst_tilt_deg_);
  EXPECT_NEAR(moved.x(), strides * target_m, 0.5 * strides * target_m);
  EXPECT_LT(std::abs(moved.y()), 0.05);
  EXPECT_LT(worst_height_error, 0.05);
  EXPECT_LT(worst_tilt_deg_, 10.0);

  Command(CommandKind::kStop);
  ASSERT_TRUE(RunUntil([](const DaemonState& s) { return s.walk.stopping; }, 0.5));
  ASSERT_TRUE(RunUntilMode(ControlMode::kBalancing, stride_s));
  const model::Vector3 stopped = truth().X_WB.translation();
  RunUntil([](const DaemonState&) { return false; }, 2.0);
  EXPECT_EQ(controller_.state().mode, ControlMode::kBalancing);
  EXPECT_EQ(controller_.state().walk.fallbacks, 0u);
  EXPECT_LT((truth().X_WB.translation() - stopped).head<2>().norm(), 0.03)
      << "standing still after the stop";
  EXPECT_LT(worst_tilt_deg_, 10.0);
}

// A scenario's walk (the demo's): the controller commands it itself, once its start has come and
// the robot stands, and not before.
class ScenarioWalkTest : public WalkDaemonTest {
 protected:
  static constexpr std::chrono::seconds kStart{4};
  ScenarioWalkTest() : WalkDaemonTest(sim::ScenarioWalk{kStart, {1.0, 0.0}}) {}
};

TEST_F(ScenarioWalkTest, TheScenariosWalkStartsAtItsTimeOnceTheRobotStands) {
  ASSERT_TRUE(RunUntilMode(ControlMode::kStanding, 3.0));
  EXPECT_FALSE(RunUntil([](const DaemonState& s) { return s.mode == ControlMode::kWalking; },
                        0.5))
      << "walking before the scenario's start";
  ASSERT_LT(measured_.stamp, kStart);
  ASSERT_TRUE(RunUntilMode(ControlMode::kWalking, 3.0));
  EXPECT_GE(measured_.stamp, kStart);
  EXPECT_EQ(controller_.state().walk.request, 1u);
}

// A walk whose mpc loop never delivers a solution: after DaemonConfig::mpc_first_solution_timeout
// the WBC stands and the fallback is counted; the robot stays up.
TEST(WalkFallbackTest, WalkWithoutAnyMpcSolutionFallsBackToTheWbcStand) {
  const config::RobotConfig robot = config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  const config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  sim::Simulation simulation(Aliengo(), sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                             sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 5);
  simulation.hardware().Init();
  simulation.hardware().Configure();
  simulation.hardware().Activate();
  DaemonConfig daemon;
  daemon.mpc_first_solution_timeout = std::chrono::milliseconds(400);
  RtCycle cycle(robot, controller, daemon);
  Locomotion locomotion(cycle.model(), robot, controller);  // never stepped: no solution ever
  cycle.AttachLocomotion(&locomotion);
  OperatorIntent intent;
  hal::RobotState measured;
  auto run = [&](double seconds) {
    for (long i = 0; i < std::lround(seconds * 250.0); ++i) {
      const hal::CycleStatus read = simulation.hardware().Read(&measured);
      const DaemonState& state = cycle.Step(measured.stamp, measured, read, intent, 0, {});
      cycle.RecordWrite(simulation.hardware().Write(state.command));
      for (int k = 0; k < 4; ++k) simulation.Step();
    }
  };
  intent = {1, Request::kStand, 0};
  run(3.0);
  ASSERT_EQ(cycle.state().mode, ControlMode::kStanding);
  intent = {2, Request::kWalk, 0, {1.0, 0.0}};
  run(0.2);
  EXPECT_EQ(cycle.state().mode, ControlMode::kWalking);
  EXPECT_EQ(cycle.state().walk.tracked_solution, 0u);
  run(0.4);
  EXPECT_EQ(cycle.state().mode, ControlMode::kBalancing);
  EXPECT_EQ(cycle.state().walk.fallbacks, 1u);
  run(1.0);
  EXPECT_EQ(cycle.state().mode, ControlMode::kBalancing);
  EXPECT_LT(TiltDeg(simulation.robot().truth().X_WB.linear()), 5.0);
}

// Without a Locomotion attached, a walk request changes nothing.
TEST(WalkFallbackTest, WalkRequestWithoutLocomotionIsIgnored) {
  const config::RobotConfig robot = config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  const config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  RtCycle cycle(robot, controller, DaemonConfig{});
  hal::RobotState measured;
  for (std::size_t j = 0; j < measured.joints.size(); ++j) {
    measured.joints[j].position = robot.nominal_stance[j];
  }
  measured.imu.valid = true;
  cycle.Step(nanoseconds(4'000'000), measured, hal::CycleStatus::kOk, {1, Request::kWalk, 0}, 0, {});
  EXPECT_EQ(cycle.state().mode, ControlMode::kDamping);
  EXPECT_EQ(cycle.state().walk.request, 0u);
}

// A robot whose trunk is not upright (here on its side) is not handed to the WBC: the walk is
// ignored and the joint-space hold goes on.
TEST(WalkFallbackTest, WalkRequestOfARobotOnItsSideIsIgnored) {
  const config::RobotConfig robot = config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  controller.stand_up.duration_s = 0.1;
  RtCycle cycle(robot, controller, DaemonConfig{});
  Locomotion locomotion(cycle.model(), robot, controller);
  cycle.AttachLocomotion(&locomotion);
  hal::RobotState measured;
  for (std::size_t j = 0; j < measured.joints.size(); ++j) {
    measured.joints[j] = hal::JointState{robot.nominal_stance[j], 0.0, 0.0, 30.0, hal::kJointOk};
  }
  measured.imu.valid = true;
  measured.imu.accel_B = {0.0, 9.81, 0.0};
  measured.imu.quaternion_WB = {std::sqrt(0.5), std::sqrt(0.5), 0.0, 0.0};  // rolled 90 degrees
  auto step = [&](std::int64_t ms, const OperatorIntent& intent) {
    measured.stamp = std::chrono::milliseconds(ms);
    return cycle.Step(measured.stamp, measured, hal::CycleStatus::kOk, intent, 0, {}).mode;
  };
  const OperatorIntent stand{1, Request::kStand, 0};
  step(4, stand);
  ControlMode mode = ControlMode::kDamping;
  for (std::int64_t ms = 8; ms < 400; ms += 4) mode = step(ms, stand);
  ASSERT_EQ(mode, ControlMode::kStanding)
      << "fault " << ToString(cycle.state().safety.reason) << " joint "
      << cycle.state().safety.reason_joint;
  EXPECT_EQ(step(400, {2, Request::kWalk, 0, {1.0, 0.0}}), ControlMode::kStanding);
  EXPECT_EQ(cycle.state().walk.request, 0u);
  EXPECT_FALSE(cycle.balance().engaged());
}

}  // namespace
}  // namespace surefoot::daemon
