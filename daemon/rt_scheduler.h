#pragma once
/// @file
/// The real-time scheduler: the `rt` thread runs the RtCycle on absolute deadlines; an `mpc`
/// thread runs a PlanningComponent, a `supervisor` thread a SupervisorComponent and a `planner`
/// thread (ordinary scheduling, never waited for) a BackgroundComponent, each only if one is
/// given. Hand-offs are single-writer and wait-free: the rt thread publishes its state in
/// a SeqLock (and the shared-memory segment), the supervisor thread its OperatorIntent in a
/// TripleBuffer; e-stops are an atomic counter any thread may bump. The rt thread never waits
/// on another thread.

#include <atomic>
#include <chrono>
#include <cstdint>

#include "config/controller_config.h"
#include "daemon/components.h"
#include "daemon/daemon_config.h"
#include "daemon/rt_cycle.h"
#include "daemon/rt_thread.h"
#include "daemon/shm_state.h"
#include "daemon/wait_free.h"

namespace surefoot::daemon {

/// Periods of the three loops: a value.
struct SchedulerPeriods {
  std::chrono::nanoseconds rt{0};
  std::chrono::nanoseconds mpc{0};
  std::chrono::nanoseconds supervisor{0};
};

/// From loops.wbc_rate_hz, loops.mpc_rate_hz and daemon.supervisor_rate_hz. Throws
/// std::invalid_argument naming the field if a rate is outside (0, 10000] Hz.
SchedulerPeriods PeriodsOf(const config::LoopConfig& loops, const DaemonConfig& daemon);

/// An identity (non-copyable). The hardware, cycle, components and segment must outlive it.
class RtScheduler {
 public:
  /// The rt thread runs RunHalCycle on `hardware` and `cycle`. `planner`, `supervisor` and
  /// `segment` may be null: no mpc thread, no supervisor thread (the intent stays the default
  /// one), no shared-memory state.
  RtScheduler(hal::Hardware& hardware, RtCycle& cycle, const DaemonConfig& config,
              const SchedulerPeriods& periods, PlanningComponent* planner,
              SupervisorComponent* supervisor, ShmStateWriter* segment,
              BackgroundComponent* background = nullptr);
  RtScheduler(const RtScheduler&) = delete;
  RtScheduler& operator=(const RtScheduler&) = delete;
  ~RtScheduler();

  /// Starts the threads (once). Precondition: the cycle's hardware is active.
  void Start();
  /// Asks every thread to end after its current cycle and joins them.
  void Stop();

  /// Any thread: a consistent copy of the rt loop's latest state (lock-free, may retry).
  void ReadState(DaemonState* out) const noexcept { state_.Read(out); }
  /// Any thread: rt cycles completed so far (the watchdog's sign of life).
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_acquire); }
  /// Any thread: damping at once, latched until a reset; taken by the first rt cycle that starts
  /// after the call (DaemonState::estops_taken reaches the returned count).
  std::uint64_t RequestEStop() noexcept {
    return estops_.fetch_add(1, std::memory_order_acq_rel) + 1;
  }
  /// Any thread: stop a walk (end the swing in progress, then stand), taken by the first rt
  /// cycle that starts after the call, before that cycle's intent (RtCycle::SetStopRequests;
  /// DaemonState::stops_taken reaches the returned count). Nothing happens when not walking.
  std::uint64_t RequestStop() noexcept {
    return stops_.fetch_add(1, std::memory_order_acq_rel) + 1;
  }
  /// Any thread: the requests made so far.
  std::uint64_t estops_requested() const noexcept {
    return estops_.load(std::memory_order_acquire);
  }
  std::uint64_t stops_requested() const noexcept { return stops_.load(std::memory_order_acquire); }
  /// Any thread: the mpc loop's timing (zero without a planner).
  LoopTiming ReadMpcTiming() const noexcept;

  const ThreadSetup& rt_setup() const { return rt_thread_.setup(); }

 private:
  void RunRt();
  void RunMpc();
  void RunSupervisor();
  void RunBackground();

  hal::Hardware& hardware_;
  RtCycle& cycle_;
  DaemonConfig config_;
  SchedulerPeriods periods_;
  PlanningComponent* planner_;
  SupervisorComponent* supervisor_;
  ShmStateWriter* segment_;
  BackgroundComponent* background_;

  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> estops_{0};
  std::atomic<std::uint64_t> stops_{0};
  hal::RobotState measured_;  // the rt thread's hal Read buffer
  SeqLock<DaemonState> state_;
  SeqLock<LoopTiming> mpc_timing_;
  TripleBuffer<OperatorIntent> intent_;
  RtThread rt_thread_;
  RtThread mpc_thread_;
  RtThread supervisor_thread_;
  RtThread background_thread_;
};

}  // namespace surefoot::daemon
