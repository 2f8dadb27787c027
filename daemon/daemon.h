#pragma once
/// @file
/// surefootd's life around one hal::Hardware: hardware lifecycle, memory locking, the state
/// segment, the real-time scheduler with Locomotion (the crawl MPC) on the mpc thread and the
/// Sequencer on the supervisor thread, the notify
/// protocol and its watchdog, and the controlled shutdown on SIGTERM/SIGINT.

#include <atomic>
#include <optional>
#include <string>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/locomotion.h"
#include "daemon/notify.h"
#include "daemon/rt_cycle.h"
#include "daemon/rt_scheduler.h"
#include "daemon/sequencer.h"
#include "daemon/shm_state.h"
#include "daemon/signals.h"
#include "hal/hardware.h"

namespace surefoot::daemon {

/// One line for people (STATUS=, logs): mode, faults, cycle count and rt timing.
std::string DescribeState(const DaemonState& state);

/// An identity (non-copyable). The hardware must outlive it.
class Daemon {
 public:
  /// Validates the configuration (no I/O); throws std::invalid_argument as RtCycle does.
  /// `feed_forward` as for RtCycle. `commands` (may be null; must outlive the daemon): the DDS
  /// bridge's validated commands, carried out by the Sequencer on the supervisor thread.
  Daemon(hal::Hardware& hardware, const config::RobotConfig& robot,
         const config::ControllerConfig& controller, const DaemonConfig& config,
         const StandTorques& feed_forward = {},
         CommandQueue* commands = nullptr);
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  /// Shuts down if still running.
  ~Daemon();

  /// Init, Configure and Activate the hardware, lock memory, create the state segment, start
  /// the threads, wait for the first rt cycle, then READY=1 and the watchdog pings (if the
  /// service manager asks for them). Throws std::runtime_error naming the step that failed (with
  /// hal's last_error()); the hardware is left deactivated.
  void Start();

  /// Logs mode and fault changes (stderr, STATUS=) until SIGTERM or SIGINT arrives on
  /// `signals`, then Shutdown (a second signal during the sit-down means damping at once).
  /// Returns the exit code: 0, or 1 if the hardware failed to deactivate.
  int RunUntilSignal(TerminationSignals& signals);

  /// STOPPING=1, the controlled sit-down (or damping; an e-stop if it does not end within the
  /// sit-down time and a margin), then stops the threads and deactivates the hardware. Returns
  /// false if deactivation failed. `signals` (may be null): a signal during the sit-down damps.
  bool Shutdown(TerminationSignals* signals = nullptr);

  /// Precondition: Start succeeded.
  RtScheduler& scheduler() { return *scheduler_; }
  /// Any thread, also before Start (the DDS bridge takes e-stops from its construction on): an
  /// e-stop (RtScheduler::RequestEStop); one asked for before Start is latched by the first rt
  /// cycle. Returns the count DaemonState::estops_taken reaches once it is latched.
  std::uint64_t RequestEStop() noexcept;
  /// Any thread: a direct stop (RtScheduler::RequestStop); before Start it does nothing (there
  /// is no walk to stop) and returns 0.
  std::uint64_t RequestStop() noexcept;
  /// Any thread: rt cycles completed so far (0 before Start).
  std::uint64_t rt_cycles() const noexcept;
  const Locomotion& locomotion() const { return locomotion_; }
  Locomotion& locomotion() { return locomotion_; }
  const StridePlannerComponent& stride_planner() const { return stride_planner_; }
  /// Any thread: ValidatedCommand::id of the last operator command the supervisor applied.
  std::uint64_t applied_command_id() const noexcept { return sequencer_.applied_command_id(); }
  /// Any thread: ValidatedCommand::id of the last one a direct stop superseded.
  std::uint64_t superseded_command_id() const noexcept {
    return sequencer_.superseded_command_id();
  }

 private:
  void ReportChanges();

  hal::Hardware& hardware_;
  DaemonConfig config_;
  SchedulerPeriods periods_;
  RtCycle cycle_;
  Locomotion locomotion_;  // the mpc thread's part
  StridePlannerComponent stride_planner_;  // the planner thread's part
  Sequencer sequencer_;
  std::optional<ShmStateWriter> segment_;
  std::optional<RtScheduler> scheduler_;
  std::atomic<RtScheduler*> live_scheduler_{nullptr};  // scheduler_ once it exists
  std::atomic<std::uint64_t> early_estops_{0};         // e-stops asked for before that
  std::optional<WatchdogPinger> watchdog_;
  bool running_ = false;
  bool reported_truncation_ = false;
  ControlMode reported_mode_ = ControlMode::kDamping;
  std::uint32_t reported_faults_ = 0;
};

}  // namespace surefoot::daemon
