#include "daemon/rt_scheduler.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace surefoot::daemon {
namespace {

std::chrono::nanoseconds PeriodOf(double rate_hz, const char* field) {
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0)) {
    std::ostringstream message;
    message << field << " = " << rate_hz << " is out of range: (0, 10000] Hz";
    throw std::invalid_argument(message.str());
  }
  return std::chrono::nanoseconds(std::llround(1e9 / rate_hz));
}

}  // namespace

SchedulerPeriods PeriodsOf(const config::LoopConfig& loops, const DaemonConfig& daemon) {
  return {PeriodOf(loops.wbc_rate_hz, "loops.wbc_rate_hz"),
          PeriodOf(loops.mpc_rate_hz, "loops.mpc_rate_hz"),
          PeriodOf(daemon.supervisor_rate_hz, "daemon.supervisor_rate_hz")};
}

RtScheduler::RtScheduler(hal::Hardware& hardware, RtCycle& cycle, const DaemonConfig& config,
                         const SchedulerPeriods& periods, PlanningComponent* planner,
                         SupervisorComponent* supervisor, ShmStateWriter* segment,
                         BackgroundComponent* background)
    : hardware_(hardware),
      cycle_(cycle),
      config_(config),
      periods_(periods),
      planner_(planner),
      supervisor_(supervisor),
      segment_(segment),
      background_(background),
      state_(cycle.state()) {
  ValidateDaemonConfig(config_);
}

RtScheduler::~RtScheduler() { Stop(); }

void RtScheduler::Start() {
  if (running_.exchange(true)) std::abort();  // started twice: a programmer error
  rt_thread_ = RtThread("rt", config_.rt, config_.stack_prefault_bytes, [this] { RunRt(); });
  if (planner_ != nullptr) {
    mpc_thread_ = RtThread("mpc", config_.mpc, config_.stack_prefault_bytes, [this] { RunMpc(); });
  }
  if (supervisor_ != nullptr) {
    supervisor_thread_ = RtThread("supervisor", config_.supervisor, 0, [this] { RunSupervisor(); });
  }
  if (background_ != nullptr) {
    // Ordinary scheduling: the stride TO may take what the real-time threads leave.
    background_thread_ = RtThread("planner", ThreadConfig{}, 0, [this] { RunBackground(); });
  }
}

void RtScheduler::Stop() {
  running_.store(false, std::memory_order_release);
  background_thread_.Join();
  supervisor_thread_.Join();
  mpc_thread_.Join();
  rt_thread_.Join();
}

LoopTiming RtScheduler::ReadMpcTiming() const noexcept {
  LoopTiming timing;
  mpc_timing_.Read(&timing);
  return timing;
}

void RtScheduler::RunRt() {
  PeriodicTimer timer(periods_.rt);
  timer.Start();
  while (running_.load(std::memory_order_acquire)) {
    const std::chrono::nanoseconds now = timer.WaitForNextCycle();
    intent_.Fetch();
    cycle_.SetStopRequests(stops_.load(std::memory_order_acquire));
    const DaemonState& state =
        RunHalCycle(hardware_, &measured_, cycle_, now, intent_.latest(),
                    estops_.load(std::memory_order_acquire), timer.stats().Summarize());
    state_.Write(state);
    if (segment_ != nullptr) segment_->Write(state);
    cycles_.store(state.cycle, std::memory_order_release);
  }
}

void RtScheduler::RunMpc() {
  PeriodicTimer timer(periods_.mpc);
  DaemonState state;
  timer.Start();
  while (running_.load(std::memory_order_acquire)) {
    timer.WaitForNextCycle();
    state_.Read(&state);
    planner_->Step(state);
    planner_->Publish();
    mpc_timing_.Write(timer.stats().Summarize());
  }
}

void RtScheduler::RunBackground() {
  // A job is posted at most once per mpc cycle; polling at a fifth of that period adds little
  // to a TO of tens of milliseconds and needs no wake-up from the mpc thread.
  const auto poll = std::max(std::chrono::nanoseconds(std::chrono::microseconds(500)), periods_.mpc / 5);
  while (running_.load(std::memory_order_acquire)) {
    if (background_->RunPending()) {
      background_->Publish();
    } else {
      std::this_thread::sleep_for(poll);
    }
  }
}

void RtScheduler::RunSupervisor() {
  PeriodicTimer timer(periods_.supervisor);
  DaemonState state;
  OperatorIntent intent;
  timer.Start();
  while (running_.load(std::memory_order_acquire)) {
    timer.WaitForNextCycle();
    state_.Read(&state);
    supervisor_->Step(state, &intent);
    intent_.Write(intent);
  }
}

}  // namespace surefoot::daemon
