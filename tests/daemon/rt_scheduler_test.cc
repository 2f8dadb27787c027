#include "daemon/rt_scheduler.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "daemon/sequencer.h"
#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;

// Counts its calls and keeps the rt cycle of the last state it was given.
class CountingPlanner final : public PlanningComponent {
 public:
  void Step(const DaemonState& state) override {
    last_cycle.store(state.cycle);
    ++steps;
  }
  void Publish() override { ++publishes; }
  std::atomic<int> steps{0};
  std::atomic<int> publishes{0};
  std::atomic<std::uint64_t> last_cycle{0};
};

class RtSchedulerTest : public ::testing::Test {
 protected:
  RtSchedulerTest()
      : hardware_(testing::LyingPose()),
        cycle_(testing::TestRobotConfig(), testing::TestControllerConfig(),
               testing::TestDaemonConfig()) {
    hardware_.Init();
    hardware_.Configure();
    hardware_.Activate();
  }

  // Waits up to 3 s for `done(state)`.
  template <typename Predicate>
  bool WaitForState(const RtScheduler& scheduler, Predicate done) {
    DaemonState state;
    for (int i = 0; i < 300; ++i) {
      scheduler.ReadState(&state);
      if (done(state)) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return false;
  }

  SchedulerPeriods periods_{milliseconds(4), milliseconds(10), milliseconds(20)};
  testing::FakeHardware hardware_;
  RtCycle cycle_;
};

TEST_F(RtSchedulerTest, RtLoopRunsOnDeadlinesAndPublishesItsState) {
  RtScheduler scheduler(hardware_, cycle_, testing::TestDaemonConfig(), periods_, nullptr, nullptr, nullptr);
  scheduler.Start();
  ASSERT_TRUE(WaitForState(scheduler, [](const DaemonState& s) { return s.cycle >= 50; }));
  scheduler.Stop();
  DaemonState state;
  scheduler.ReadState(&state);
  EXPECT_EQ(state.cycle, scheduler.cycles());
  EXPECT_EQ(state.timing.period, milliseconds(4));
  EXPECT_EQ(state.timing.cycles + 1, state.cycle);  // timing is of the cycles before this one
  EXPECT_GT(state.timing.period_error.max, std::chrono::nanoseconds(0));
  EXPECT_EQ(state.mode, ControlMode::kDamping);  // nobody asked for more
}

TEST_F(RtSchedulerTest, SupervisorThreadDrivesTheRtLoop) {
  Sequencer sequencer(true);
  RtScheduler scheduler(hardware_, cycle_, testing::TestDaemonConfig(), periods_, nullptr, &sequencer,
                        nullptr);
  scheduler.Start();
  EXPECT_TRUE(WaitForState(scheduler, [](const DaemonState& s) {
    return s.mode == ControlMode::kStanding;
  }));
  sequencer.RequestShutdown();
  EXPECT_TRUE(WaitForState(scheduler, [&](const DaemonState&) { return sequencer.shutdown_done(); }));
}

TEST_F(RtSchedulerTest, PlannerThreadSeesTheRtStateAndPublishesEachPlan) {
  CountingPlanner planner;
  RtScheduler scheduler(hardware_, cycle_, testing::TestDaemonConfig(), periods_, &planner, nullptr, nullptr);
  scheduler.Start();
  ASSERT_TRUE(WaitForState(scheduler, [&](const DaemonState&) { return planner.steps >= 20; }));
  scheduler.Stop();
  EXPECT_EQ(planner.publishes.load(), planner.steps.load());
  EXPECT_GT(planner.last_cycle.load(), 10u);  // 20 mpc periods of 10 ms: ~50 rt cycles of 4 ms
  EXPECT_LE(planner.last_cycle.load(), scheduler.cycles());
  EXPECT_GE(scheduler.ReadMpcTiming().cycles, 19u);
}

TEST_F(RtSchedulerTest, EStopFromAnotherThreadDamps) {
  Sequencer sequencer(true);
  RtScheduler scheduler(hardware_, cycle_, testing::TestDaemonConfig(), periods_, nullptr, &sequencer,
                        nullptr);
  scheduler.Start();
  ASSERT_TRUE(WaitForState(scheduler, [](const DaemonState& s) {
    return s.mode == ControlMode::kStandingUp;
  }));
  scheduler.RequestEStop();
  EXPECT_TRUE(WaitForState(scheduler, [](const DaemonState& s) {
    return s.mode == ControlMode::kDamping && s.safety.reason == Fault::kEStop;
  }));
}

TEST(SchedulerPeriodsTest, RatesBecomePeriods) {
  const SchedulerPeriods periods = PeriodsOf(config::LoopConfig{}, DaemonConfig{});
  EXPECT_EQ(periods.rt, milliseconds(4));
  EXPECT_EQ(periods.mpc, milliseconds(10));
  EXPECT_EQ(periods.supervisor, milliseconds(20));
}

TEST(SchedulerPeriodsTest, ZeroRateIsRefusedWithTheField) {
  config::LoopConfig loops;
  loops.mpc_rate_hz = 0.0;
  try {
    PeriodsOf(loops, DaemonConfig{});
    FAIL() << "accepted mpc_rate_hz = 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "loops.mpc_rate_hz = 0 is out of range: (0, 10000] Hz");
  }
}

}  // namespace
}  // namespace surefoot::daemon
