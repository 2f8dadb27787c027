#pragma once
/// @file
/// The parts that the schedulers run beside the rt cycle, as interfaces: the planning loop's work
/// (the MPC, once it exists) and the supervisor loop's work. Implementations are identities.
/// Both schedulers (rt_scheduler.h, lockstep_scheduler.h) call the same parts.

#include <chrono>

#include "daemon/daemon_state.h"

namespace surefoot::daemon {

/// The mpc loop's work.
class PlanningComponent {
 public:
  PlanningComponent() = default;
  PlanningComponent(const PlanningComponent&) = delete;
  PlanningComponent& operator=(const PlanningComponent&) = delete;
  virtual ~PlanningComponent() = default;

  /// Plans from the rt loop's latest `state`. Runs on the mpc thread (SCHED_FIFO below the rt
  /// thread) or in lock-step; allocates nothing once running.
  virtual void Step(const DaemonState& state) = 0;
  /// Makes the plan of the last Step visible to the rt loop's controller, through a wait-free
  /// hand-off of the component's own. The real-time scheduler calls it right after Step;
  /// lock-step calls it once the plan's latency has passed in simulated time.
  virtual void Publish() = 0;
};

/// The planner loop's work (the stride TO of the probing walk): normal priority, allocates and
/// takes tens of milliseconds, and neither the rt nor the mpc thread ever waits for it. The
/// real-time scheduler runs it on its own `planner` thread; lock-step runs a pending job at once
/// and publishes its result after the job's latency in simulated time.
class BackgroundComponent {
 public:
  BackgroundComponent() = default;
  BackgroundComponent(const BackgroundComponent&) = delete;
  BackgroundComponent& operator=(const BackgroundComponent&) = delete;
  virtual ~BackgroundComponent() = default;

  /// Runs the newest pending job, if there is one (blocking; may allocate). Returns whether it
  /// ran one.
  virtual bool RunPending() = 0;
  /// Makes the result of the last job visible to its reader (a wait-free hand-off).
  virtual void Publish() = 0;
  /// The wall-clock time the last job took, s.
  virtual double last_job_s() const = 0;
};

/// The supervisor loop's work: decides what the rt loop should do next.
class SupervisorComponent {
 public:
  SupervisorComponent() = default;
  SupervisorComponent(const SupervisorComponent&) = delete;
  SupervisorComponent& operator=(const SupervisorComponent&) = delete;
  virtual ~SupervisorComponent() = default;

  /// From the rt loop's latest `state`, updates `intent` (in: the intent last published; out:
  /// the one to publish now). Runs on the supervisor thread or in lock-step.
  virtual void Step(const DaemonState& state, OperatorIntent* intent) = 0;
};

}  // namespace surefoot::daemon
