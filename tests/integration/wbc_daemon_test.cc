// The WBC inside the daemon's rt cycle (daemon/rt_cycle.h), in lock-step with the simulator: the
// daemon stands the robot up, hands it to the WBC on Request::kBalance, which holds the nominal
// height, and sits it down again on request.

#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "daemon/daemon_config.h"
#include "daemon/rt_cycle.h"
#include "tests/integration/wbc_sim_rig.h"

namespace surefoot::wbc {
namespace {

class WbcDaemonTest : public ::testing::Test {
 protected:
  WbcDaemonTest()
      : robot_(config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml")),
        controller_(config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml")),
        simulation_(testing::Aliengo(), sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                    sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 61),
        cycle_(robot_, controller_, daemon::DaemonConfig{}) {
    simulation_.hardware().Init();
    simulation_.hardware().Configure();
    simulation_.hardware().Activate();
  }

  void Request(daemon::Request request) {
    ++intent_.sequence;
    intent_.request = request;
  }

  // One rt cycle (read, step, write) and the four physics steps after it.
  const daemon::DaemonState& Cycle() {
    const hal::CycleStatus read = simulation_.hardware().Read(&measured_);
    const daemon::DaemonState& state =
        cycle_.Step(measured_.stamp, measured_, read, intent_, 0, daemon::LoopTiming{});
    cycle_.RecordWrite(simulation_.hardware().Write(state.command));
    for (int i = 0; i < 4; ++i) simulation_.Step();
    return state;
  }

  // Cycles until `mode` (true) or `seconds` pass (false).
  bool RunUntil(daemon::ControlMode mode, double seconds) {
    for (long i = 0; i < std::lround(seconds * 250.0); ++i) {
      if (Cycle().mode == mode) return true;
    }
    return false;
  }

  config::RobotConfig robot_;
  config::ControllerConfig controller_;
  sim::Simulation simulation_;
  daemon::RtCycle cycle_;
  daemon::OperatorIntent intent_;
  hal::RobotState measured_;
};

TEST_F(WbcDaemonTest, BalanceRequestHandsTheStandingRobotToTheWbc) {
  Request(daemon::Request::kStand);
  ASSERT_TRUE(RunUntil(daemon::ControlMode::kStanding, 5.0));
  Request(daemon::Request::kBalance);
  ASSERT_TRUE(RunUntil(daemon::ControlMode::kBalancing, 0.1));
  for (int i = 0; i < 500; ++i) Cycle();  // 2 s for the height transition
  const double nominal = controller_.gait.nominal_height_m;
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const daemon::DaemonState& state = Cycle();
    ASSERT_EQ(state.mode, daemon::ControlMode::kBalancing);
    ASSERT_EQ(state.command.joints[0].mode, hal::CommandMode::kTorque);
    worst = std::max(worst, std::abs(simulation_.robot().truth().X_WB.translation().z() - nominal));
  }
  std::printf("daemon + WBC: height error max %.2f mm over 2 s of balancing\n", 1e3 * worst);
  EXPECT_LT(worst, 0.01);
  EXPECT_EQ(cycle_.balance().output().qp_status, QpStatus::kOk);
}

TEST_F(WbcDaemonTest, SitDownFromBalancingLeavesTheWbc) {
  Request(daemon::Request::kStand);
  ASSERT_TRUE(RunUntil(daemon::ControlMode::kStanding, 5.0));
  Request(daemon::Request::kBalance);
  ASSERT_TRUE(RunUntil(daemon::ControlMode::kBalancing, 0.1));
  Cycle();
  Request(daemon::Request::kSitDown);
  EXPECT_EQ(Cycle().mode, daemon::ControlMode::kSittingDown);
  EXPECT_FALSE(cycle_.balance().engaged());
  EXPECT_EQ(cycle_.state().command.joints[0].mode, hal::CommandMode::kPd);
}

}  // namespace
}  // namespace surefoot::wbc
