#pragma once
/// @file
/// The deterministic lock-step scheduler: the same RtCycle and components as the real-time
/// scheduler, called in a fixed order in simulated time, for headless runs. A plan takes effect
/// after a latency (by default the measured solve time of its Step), so a run stays honest about
/// computation time.

#include <chrono>
#include <cstdint>
#include <optional>

#include "daemon/components.h"
#include "daemon/rt_cycle.h"
#include "daemon/rt_scheduler.h"

namespace surefoot::daemon {

/// An identity (non-copyable). The cycle and components must outlive it.
class LockStepScheduler {
 public:
  /// `planner`, `supervisor` and `background` may be null. `planning_latency`: how long after its
  /// Step a plan is published; nullopt = the wall-clock time that Step took (a fixed value makes
  /// runs repeatable bit for bit). `background_latency`: the same for a job of `background` (the
  /// stride TO), which runs right after the planning Step that posted it.
  LockStepScheduler(RtCycle& cycle, const SchedulerPeriods& periods, PlanningComponent* planner,
                    SupervisorComponent* supervisor,
                    std::optional<std::chrono::nanoseconds> planning_latency = std::nullopt,
                    BackgroundComponent* background = nullptr,
                    std::optional<std::chrono::nanoseconds> background_latency = std::nullopt);
  LockStepScheduler(const LockStepScheduler&) = delete;
  LockStepScheduler& operator=(const LockStepScheduler&) = delete;

  /// One rt cycle at simulated time `now` on `measured` (what hal Read returned, with
  /// `read_status`), in this order: the supervisor (when due), the publication of a plan (and of a
  /// background job's result) whose latency has passed, the rt cycle, planning (when due and no
  /// plan is still pending, as a busy mpc thread would), then a pending background job (when none
  /// is in flight, as a busy planner thread would). The caller writes the returned state's `command` (and may report
  /// the result with RecordWrite), then advances the world, normally by one rt period.
  /// Precondition: `now` increases from call to call.
  const DaemonState& Tick(std::chrono::nanoseconds now, const hal::RobotState& measured,
                          hal::CycleStatus read_status = hal::CycleStatus::kOk);
  void RecordWrite(hal::CycleStatus status) { cycle_.RecordWrite(status); }

  /// Damping at once, latched until a reset (takes effect at the next Tick).
  void RequestEStop() { ++estops_; }
  /// A direct stop (RtScheduler::RequestStop), taken at the next Tick.
  void RequestStop() { cycle_.SetStopRequests(++stops_); }

  const DaemonState& state() const { return cycle_.state(); }

 private:
  RtCycle& cycle_;
  SchedulerPeriods periods_;
  PlanningComponent* planner_;
  SupervisorComponent* supervisor_;
  std::optional<std::chrono::nanoseconds> planning_latency_;

  bool started_ = false;
  std::chrono::nanoseconds last_tick_{0};
  std::chrono::nanoseconds next_supervisor_{0};
  std::chrono::nanoseconds next_planning_{0};
  std::optional<std::chrono::nanoseconds> pending_plan_at_;
  BackgroundComponent* background_;
  std::optional<std::chrono::nanoseconds> background_latency_;
  std::optional<std::chrono::nanoseconds> pending_job_at_;
  OperatorIntent intent_;
  std::uint64_t estops_ = 0;
  std::uint64_t stops_ = 0;
};

}  // namespace surefoot::daemon
