#include "daemon/lockstep_scheduler.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "daemon/sequencer.h"
#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

// Records when each call happens, counted in rt cycles completed so far.
struct Log {
  const RtCycle* cycle;
  std::vector<std::string> events;
  void Add(const char* what) { events.push_back(what + std::to_string(cycle->state().cycle)); }
};

// hal Read -> Tick -> hal Write, as a scenario runner does.
const DaemonState& Tick(LockStepScheduler& scheduler, testing::FakeHardware& hardware,
                        std::chrono::nanoseconds now) {
  hal::RobotState measured;
  const hal::CycleStatus read = hardware.Read(&measured);
  const DaemonState& state = scheduler.Tick(now, measured, read);
  scheduler.RecordWrite(hardware.Write(state.command));
  return state;
}

class RecordingPlanner final : public PlanningComponent {
 public:
  explicit RecordingPlanner(Log* log) : log_(log) {}
  void Step(const DaemonState& state) override {
    log_->Add("plan@");
    last_cycle_seen = state.cycle;
  }
  void Publish() override { log_->Add("publish@"); }
  std::uint64_t last_cycle_seen = 0;

 private:
  Log* log_;
};

class RecordingSupervisor final : public SupervisorComponent {
 public:
  explicit RecordingSupervisor(Log* log) : log_(log) {}
  void Step(const DaemonState&, OperatorIntent*) override { log_->Add("supervise@"); }

 private:
  Log* log_;
};

class LockStepTest : public ::testing::Test {
 protected:
  LockStepTest()
      : hardware_(testing::LyingPose()),
        cycle_(testing::TestRobotConfig(), testing::TestControllerConfig(),
               testing::TestDaemonConfig()) {
    hardware_.Init();
    hardware_.Configure();
    hardware_.Activate();
  }

  // rt 4 ms, mpc 10 ms, supervisor 20 ms.
  SchedulerPeriods periods_{milliseconds(4), milliseconds(10), milliseconds(20)};
  testing::FakeHardware hardware_;
  RtCycle cycle_;
};

TEST_F(LockStepTest, CallsThePartsInAFixedOrderAtTheirRates) {
  Log log{&cycle_, {}};
  RecordingPlanner planner(&log);
  RecordingSupervisor supervisor(&log);
  LockStepScheduler scheduler(cycle_, periods_, &planner, &supervisor, milliseconds(4));
  for (int tick = 0; tick < 6; ++tick) Tick(scheduler, hardware_, milliseconds(4 * tick));
  // t = 0: supervise, rt 1, plan; t = 4: publish (latency 4 ms), rt 2; t = 12: plan due (10 ms)
  // after rt 4; t = 16: publish; t = 20: supervise, plan.
  const std::vector<std::string> expected = {"supervise@0", "plan@1",  "publish@1", "plan@4",
                                             "publish@4",   "supervise@5", "plan@6"};
  EXPECT_EQ(log.events, expected);
  EXPECT_EQ(planner.last_cycle_seen, 6u);
}

TEST_F(LockStepTest, PlanningWaitsWhileAPlanIsPending) {
  Log log{&cycle_, {}};
  RecordingPlanner planner(&log);
  LockStepScheduler scheduler(cycle_, periods_, &planner, nullptr, milliseconds(25));
  for (int tick = 0; tick < 15; ++tick) Tick(scheduler, hardware_, milliseconds(4 * tick));
  // Latency 25 ms > period 10 ms: plan at 0, published at 28 ms, next plan at 28, ...
  const std::vector<std::string> expected = {"plan@1", "publish@7", "plan@8", "publish@14",
                                             "plan@15"};
  EXPECT_EQ(log.events, expected);
}

TEST_F(LockStepTest, MeasuredLatencyPublishesAtTheNextTickForAQuickPlan) {
  Log log{&cycle_, {}};
  RecordingPlanner planner(&log);
  LockStepScheduler scheduler(cycle_, periods_, &planner, nullptr);
  Tick(scheduler, hardware_, milliseconds(0));
  Tick(scheduler, hardware_, milliseconds(4));
  ASSERT_EQ(log.events.size(), 2u);
  EXPECT_EQ(log.events[1], "publish@1");  // recording takes far less than one 4 ms period
}

TEST_F(LockStepTest, SequencerStandsUpOnStartAndSitsDownOnShutdown) {
  Sequencer sequencer(true);
  LockStepScheduler scheduler(cycle_, periods_, nullptr, &sequencer);
  nanoseconds now{0};
  auto run = [&](nanoseconds duration) {
    for (const nanoseconds end = now + duration; now < end; now += periods_.rt) {
      Tick(scheduler, hardware_, now);
    }
  };
  run(milliseconds(800));
  EXPECT_EQ(scheduler.state().mode, ControlMode::kStanding);
  sequencer.RequestShutdown();
  run(milliseconds(100));
  EXPECT_EQ(scheduler.state().mode, ControlMode::kSittingDown);
  EXPECT_FALSE(sequencer.shutdown_done());
  run(milliseconds(400));
  EXPECT_EQ(scheduler.state().mode, ControlMode::kDamping);
  EXPECT_TRUE(sequencer.shutdown_done());
}

TEST_F(LockStepTest, EStopDampsAtTheNextTick) {
  Sequencer sequencer(true);
  LockStepScheduler scheduler(cycle_, periods_, nullptr, &sequencer);
  for (int tick = 0; tick < 50; ++tick) Tick(scheduler, hardware_, milliseconds(4 * tick));
  ASSERT_EQ(scheduler.state().mode, ControlMode::kStandingUp);
  scheduler.RequestEStop();
  Tick(scheduler, hardware_, milliseconds(200));
  EXPECT_EQ(scheduler.state().mode, ControlMode::kDamping);
  EXPECT_EQ(scheduler.state().safety.reason, Fault::kEStop);
}

TEST(LockStepRepeatTest, TwoRunsWithAFixedLatencyAreIdentical) {
  auto run = [] {
    testing::FakeHardware hardware(testing::LyingPose());
    hardware.Init();
    hardware.Configure();
    hardware.Activate();
    RtCycle cycle(testing::TestRobotConfig(), testing::TestControllerConfig(),
                  testing::TestDaemonConfig());
    Sequencer sequencer(true);
    LockStepScheduler scheduler(cycle, {milliseconds(4), milliseconds(10), milliseconds(20)},
                                nullptr, &sequencer, milliseconds(3));
    std::vector<double> trace;
    for (int tick = 0; tick < 200; ++tick) {
      trace.push_back(Tick(scheduler, hardware, milliseconds(4 * tick)).measured.joints[2].position);
    }
    return trace;
  };
  const std::vector<double> first = run();
  EXPECT_EQ(first, run());
  EXPECT_NE(first.front(), first.back());  // the robot did move
}

}  // namespace
}  // namespace surefoot::daemon
