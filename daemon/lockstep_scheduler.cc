#include "daemon/lockstep_scheduler.h"

#include <cstdlib>

#include "daemon/rt_thread.h"

namespace surefoot::daemon {

LockStepScheduler::LockStepScheduler(RtCycle& cycle, const SchedulerPeriods& periods,
                                     PlanningComponent* planner, SupervisorComponent* supervisor,
                                     std::optional<std::chrono::nanoseconds> planning_latency,
                                     BackgroundComponent* background,
                                     std::optional<std::chrono::nanoseconds> background_latency)
    : cycle_(cycle),
      periods_(periods),
      planner_(planner),
      supervisor_(supervisor),
      planning_latency_(planning_latency),
      background_(background),
      background_latency_(background_latency) {}

const DaemonState& LockStepScheduler::Tick(std::chrono::nanoseconds now,
                                           const hal::RobotState& measured,
                                           hal::CycleStatus read_status) {
  if (!started_) {
    started_ = true;
    next_supervisor_ = now;
    next_planning_ = now;
  } else if (now <= last_tick_) {
    std::abort();  // simulated time must advance: a programmer error
  }
  last_tick_ = now;

  if (supervisor_ != nullptr && now >= next_supervisor_) {
    supervisor_->Step(cycle_.state(), &intent_);
    while (next_supervisor_ <= now) next_supervisor_ += periods_.supervisor;
  }
  if (pending_plan_at_ && now >= *pending_plan_at_) {
    planner_->Publish();
    pending_plan_at_.reset();
  }
  if (pending_job_at_ && now >= *pending_job_at_) {
    background_->Publish();
    pending_job_at_.reset();
  }
  const DaemonState& state = cycle_.Step(now, measured, read_status, intent_, estops_, LoopTiming{});
  if (planner_ != nullptr && !pending_plan_at_ && now >= next_planning_) {
    const std::chrono::nanoseconds started = MonotonicNow();
    planner_->Step(state);
    pending_plan_at_ = now + planning_latency_.value_or(MonotonicNow() - started);
    while (next_planning_ <= now) next_planning_ += periods_.mpc;
  }
  if (background_ != nullptr && !pending_job_at_) {
    const std::chrono::nanoseconds started = MonotonicNow();
    if (background_->RunPending()) {
      pending_job_at_ = now + background_latency_.value_or(MonotonicNow() - started);
    }
  }
  return state;
}

}  // namespace surefoot::daemon
