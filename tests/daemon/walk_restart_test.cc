// "A walk ends by itself": the mpc loop plans from the rt loop's latest state, so a solution it
// finishes just after a walk ended was planned from a state of that walk. Published after the
// walk ended, it reached the rt loop as the newest solution when the next walk started, was
// taken for the new walk's own (its sequence number was above the new walk's floor), found
// late, and ended the new walk at once (a fallback; the operator's client then exited, and the
// daemon's log blamed the operator's liveliness). Here the race is made deterministic: the mpc
// step on the last walking state runs after the walk ended, its solution is published before the
// next walk starts, and that walk must not fall back. RtCycle and Locomotion on the ODE robot,
// stepped by hand (no threads). Seeded.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "config/config_loader.h"
#include "daemon/daemon_config.h"
#include "daemon/locomotion.h"
#include "daemon/rt_cycle.h"
#include "model/algorithms.h"
#include "sim/simulation.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::daemon {
namespace {

using sim::testing::Aliengo;

class WalkRestartTest : public ::testing::Test {
 protected:
  WalkRestartTest()
      : robot_(config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml")),
        controller_(config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml")),
        simulation_(Aliengo(), sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                    sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), 11),
        cycle_(robot_, controller_, DaemonConfig{}),
        locomotion_(cycle_.model(), robot_, controller_) {
    cycle_.AttachLocomotion(&locomotion_);
    simulation_.hardware().Init();
    simulation_.hardware().Configure();
    simulation_.hardware().Activate();
  }

  // One rt cycle and its physics; the mpc loop (Step, then Publish at once) every third cycle
  // unless `plan` is false.
  const DaemonState& Cycle(bool plan = true) {
    const hal::CycleStatus read = simulation_.hardware().Read(&measured_);
    const DaemonState& state = cycle_.Step(measured_.stamp, measured_, read, intent_, 0, {});
    cycle_.RecordWrite(simulation_.hardware().Write(state.command));
    for (int k = 0; k < 4; ++k) simulation_.Step();
    if (plan && ++cycles_ % 3 == 0) {
      locomotion_.Step(state);
      locomotion_.Publish();
    }
    return state;
  }

  template <typename Predicate>
  bool RunUntil(Predicate done, double seconds, bool plan = true) {
    for (long i = 0; i < std::lround(seconds * 250.0); ++i) {
      if (done(Cycle(plan))) return true;
    }
    return false;
  }

  void Ask(Request request) {
    ++intent_.sequence;
    intent_.request = request;
  }

  config::RobotConfig robot_;
  config::ControllerConfig controller_;
  sim::Simulation simulation_;
  RtCycle cycle_;
  Locomotion locomotion_;
  OperatorIntent intent_;
  hal::RobotState measured_;
  long cycles_ = 0;
};

TEST_F(WalkRestartTest, ASolutionOfTheLastWalkPublishedAfterItEndedDoesNotEndTheNextWalk) {
  Ask(Request::kStand);
  ASSERT_TRUE(RunUntil([](const DaemonState& s) { return s.mode == ControlMode::kStanding; },
                       5.0));
  RunUntil([](const DaemonState&) { return false; }, 0.5);

  // The first walk: walking on the MPC's solutions, then stopped.
  Ask(Request::kWalk);
  ASSERT_TRUE(RunUntil([](const DaemonState& s) { return s.walk.tracked_solution > 0; }, 1.0));
  RunUntil([](const DaemonState&) { return false; }, 1.0);
  ASSERT_EQ(cycle_.state().mode, ControlMode::kWalking);
  Ask(Request::kStand);  // stop: the swing in progress ends, then the WBC stands
  DaemonState last_walking = cycle_.state();
  ASSERT_TRUE(RunUntil(
      [&](const DaemonState& s) {
        if (s.mode == ControlMode::kWalking) last_walking = s;
        return s.mode == ControlMode::kBalancing;
      },
      controller_.gait.stride_duration_s + 1.0));
  ASSERT_EQ(cycle_.state().walk.fallbacks, 0u);

  // Standing a while, without the mpc loop (it plans nothing while the rt loop stands anyway).
  RunUntil([](const DaemonState&) { return false; }, 0.5, /*plan=*/false);

  // The mpc thread's step that read the walk's last state finishes now: its solution is
  // published after the walk ended.
  locomotion_.Step(last_walking);
  locomotion_.Publish();

  // The next walk: it waits for a solution of its own, and walks.
  Ask(Request::kWalk);
  ASSERT_EQ(Cycle(/*plan=*/false).mode, ControlMode::kWalking);
  EXPECT_EQ(cycle_.state().walk.fallbacks, 0u) << "the stale solution ended the new walk";
  EXPECT_EQ(cycle_.state().walk.tracked_solution, 0u)
      << "the new walk tracks a solution planned for the previous one";
  ASSERT_TRUE(RunUntil([](const DaemonState& s) { return s.walk.tracked_solution > 0; }, 1.0));
  RunUntil([](const DaemonState&) { return false; }, 0.5);
  EXPECT_EQ(cycle_.state().mode, ControlMode::kWalking);
  EXPECT_EQ(cycle_.state().walk.fallbacks, 0u);
  EXPECT_EQ(cycle_.state().walk.walk, 2u);
}

}  // namespace
}  // namespace surefoot::daemon
