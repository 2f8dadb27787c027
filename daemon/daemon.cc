#include "daemon/daemon.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "daemon/async_log.h"
#include "daemon/rt_thread.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;

double Microseconds(std::chrono::nanoseconds duration) {
  return std::chrono::duration<double, std::micro>(duration).count();
}

// Polls `done` every millisecond until it holds or `timeout` passes.
template <typename Predicate>
bool WaitFor(Predicate done, std::chrono::nanoseconds timeout) {
  const auto deadline = MonotonicNow() + timeout;
  while (!done()) {
    if (MonotonicNow() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return true;
}

}  // namespace

std::string DescribeState(const DaemonState& state) {
  std::ostringstream line;
  line.precision(1);
  line << std::fixed << ToString(state.mode);
  if (state.safety.damping) {
    line << " (fault: " << ToString(state.safety.reason);
    if (state.safety.reason_joint >= 0) line << ", joint " << state.safety.reason_joint;
    line << "; latched: " << DescribeFaults(state.safety.faults) << ")";
  }
  line << "; cycle " << state.cycle << "; rt period error p50/p99/max "
       << Microseconds(state.timing.period_error.p50) << "/"
       << Microseconds(state.timing.period_error.p99) << "/"
       << Microseconds(state.timing.period_error.max) << " us, cycle time p99 "
       << Microseconds(state.timing.cycle_time.p99) << " us, deadline misses "
       << state.timing.deadline_misses;
  return line.str();
}

Daemon::Daemon(hal::Hardware& hardware, const config::RobotConfig& robot,
               const config::ControllerConfig& controller, const DaemonConfig& config,
               const StandTorques& feed_forward, CommandQueue* commands)
    : hardware_(hardware),
      config_(config),
      periods_(PeriodsOf(controller.loops, config)),
      cycle_(robot, controller, config, feed_forward),
      locomotion_(cycle_.model(), robot, controller),
      stride_planner_(locomotion_.stride_planning(), locomotion_.centroidal_model(), controller),
      sequencer_(config.stand_on_start, commands) {
  cycle_.AttachLocomotion(&locomotion_);
}

Daemon::~Daemon() { Shutdown(); }

void Daemon::Start() {
  auto require = [this](hal::TransitionStatus status, const char* step) {
    if (status != hal::TransitionStatus::kOk) {
      throw std::runtime_error(std::string("hal ") + step + " failed: " + hardware_.last_error());
    }
  };
  require(hardware_.Init(), "init");
  require(hardware_.Configure(), "configure");
  if (config_.lock_memory) LockMemory();
  if (!config_.state_segment.empty()) segment_.emplace(config_.state_segment);
  require(hardware_.Activate(), "activate");
  try {
    scheduler_.emplace(hardware_, cycle_, config_, periods_, &locomotion_, &sequencer_,
                       segment_ ? &*segment_ : nullptr, &stride_planner_);
    // From here on e-stops go to the scheduler; those asked for before go to it now (so the
    // first rt cycle latches them).
    live_scheduler_.store(&*scheduler_, std::memory_order_release);
    for (std::uint64_t i = early_estops_.load(); i > 0; --i) scheduler_->RequestEStop();
    scheduler_->Start();
    if (!WaitFor([this] { return scheduler_->cycles() > 0; }, std::chrono::seconds(2))) {
      throw std::runtime_error("the rt loop did not complete a cycle within 2 s");
    }
  } catch (...) {
    live_scheduler_.store(nullptr, std::memory_order_release);
    scheduler_.reset();
    hardware_.Deactivate();
    throw;
  }
  running_ = true;
  const ThreadSetup& rt = scheduler_->rt_setup();
  AsyncLog::Instance().Printf("surefootd: rt loop at %.0f Hz: SCHED_FIFO %d %s, cpu %d %s",
               1e9 / static_cast<double>(periods_.rt.count()), config_.rt.priority,
               std::string(ToString(rt.scheduling)).c_str(), config_.rt.cpu,
               std::string(ToString(rt.affinity)).c_str());
  DaemonState state;
  scheduler_->ReadState(&state);
  NotifyReady(DescribeState(state));
  if (const auto interval = WatchdogInterval()) {
    watchdog_.emplace(*interval, [this] { return scheduler_->cycles(); });
  }
}

std::uint64_t Daemon::RequestEStop() noexcept {
  if (RtScheduler* scheduler = live_scheduler_.load(std::memory_order_acquire)) {
    return scheduler->RequestEStop();
  }
  return early_estops_.fetch_add(1, std::memory_order_acq_rel) + 1;
}

std::uint64_t Daemon::RequestStop() noexcept {
  RtScheduler* scheduler = live_scheduler_.load(std::memory_order_acquire);
  return scheduler != nullptr ? scheduler->RequestStop() : 0;
}

std::uint64_t Daemon::rt_cycles() const noexcept {
  const RtScheduler* scheduler = live_scheduler_.load(std::memory_order_acquire);
  return scheduler != nullptr ? scheduler->cycles() : 0;
}

void Daemon::ReportChanges() {
  if (segment_ && !reported_truncation_ && segment_->truncated()) {
    reported_truncation_ = true;
    AsyncLog::Instance().Printf(
        "surefootd: state segment %s was truncated by another process: the state is no longer "
        "published there (the daemon runs on)",
        segment_->name().c_str());
  }
  DaemonState state;
  scheduler_->ReadState(&state);
  if (state.mode == reported_mode_ && state.safety.faults == reported_faults_) return;
  reported_mode_ = state.mode;
  reported_faults_ = state.safety.faults;
  std::string line = DescribeState(state);
  // The hardware's own word on a fault (which bus, joint, call): what an operator needs first.
  if (state.safety.damping) {
    const std::string why = hardware_.last_error();
    if (!why.empty()) line += "; hal: " + why;
  }
  AsyncLog::Instance().Printf("surefootd: %s", line.c_str());
  NotifyStatus(line);
}

int Daemon::RunUntilSignal(TerminationSignals& signals) {
  int signal = 0;
  while (signal == 0) {
    signal = signals.Wait(milliseconds(100));
    ReportChanges();
  }
  AsyncLog::Instance().Printf("surefootd: signal %d: sitting down", signal);
  return Shutdown(&signals) ? 0 : 1;
}

bool Daemon::Shutdown(TerminationSignals* signals) {
  if (!running_) return true;
  running_ = false;
  NotifyStopping("sitting down");
  sequencer_.RequestShutdown();
  const bool sat_down = WaitFor(
      [&] {
        if (signals != nullptr && signals->Wait(milliseconds(0)) != 0) {
          scheduler_->RequestEStop();  // asked twice: damping at once
        }
        return sequencer_.shutdown_done();
      },
      config_.sit_down_duration + std::chrono::seconds(2));
  if (!sat_down) {
    scheduler_->RequestEStop();
    const std::uint64_t cycles = scheduler_->cycles();
    WaitFor([&] { return scheduler_->cycles() > cycles + 1; }, milliseconds(100));
  }
  ReportChanges();
  watchdog_.reset();
  scheduler_->Stop();
  segment_.reset();
  if (hardware_.Deactivate() != hal::TransitionStatus::kOk) {
    AsyncLog::Instance().Printf("surefootd: hal deactivate failed: %s",
                                hardware_.last_error().c_str());
    return false;
  }
  return true;
}

}  // namespace surefoot::daemon
