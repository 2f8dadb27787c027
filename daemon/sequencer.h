#pragma once
/// @file
/// The supervisor loop's work until the probing state machine exists: the daemon's own sequence
/// and the operator's commands. Stand up once the loop runs (if asked to); carry out the
/// validated commands of the DDS bridge one after the other, in order (stand, damp, walk, stop
/// as "stand still", return-safe, reset; the e-stop itself, and the walking operator's stop,
/// reach the rt loop directly through RtScheduler::RequestEStop and RequestStop); on shutdown
/// sit down (or stay damping), then tell the main thread that the robot is safe.
///
/// Each command's outcome is published for the bridge, which replies only then:
/// applied_command_id() once the rt loop took the intent it made, superseded_command_id() when
/// a direct stop that the bridge requested after validating it took effect first.

#include <array>
#include <atomic>
#include <cstdint>

#include "daemon/command_validator.h"
#include "daemon/components.h"
#include "daemon/wait_free.h"

namespace surefoot::daemon {

/// The robot's mode as operators see it, from the rt loop's state: FAULT while a fault is
/// latched, else the controller's mode.
OperatorMode OperatorModeOf(const DaemonState& state);

/// An identity. `Step` runs on the supervisor thread; the other calls are for any thread.
class Sequencer final : public SupervisorComponent {
 public:
  static constexpr double kTargetTolerance_m = 0.05;  ///< a walk to a target stops this close
  static constexpr double kReaim_rad = 0.26;          ///< about 15 degrees

  /// `commands` (may be null: no operator commands) is read on the supervisor thread only and
  /// must outlive the sequencer.
  explicit Sequencer(bool stand_on_start, CommandQueue* commands = nullptr)
      : stand_on_start_(stand_on_start), commands_(commands) {}

  /// A command maps to the rt loop's requests: stand -> kStand; damp -> kSitDown when up
  /// (nothing while already sitting down, kDamp otherwise); stop -> kStand (stand still; while
  /// walking: end the swing, then stand; a no-op while standing); walk -> kWalk in the command's
  /// direction, or, for a walk to a target, towards the target from the estimated base (re-aimed
  /// when the bearing turns by more than kReaim_rad, and a stop once within kTargetTolerance_m);
  /// reset -> one more reset; e-stop -> nothing more; return-safe -> kReturnSafe (a probing walk
  /// puts its probing foot back on its latest safe foothold and stops).
  /// One command at a time: the next is taken once the rt loop took the previous one's intent.
  /// Commands after RequestShutdown are not applied.
  void Step(const DaemonState& state, OperatorIntent* intent) override;

  /// Any thread: asks for the controlled sit-down (damping if the robot is not up).
  void RequestShutdown() noexcept { shutdown_requested_.store(true, std::memory_order_release); }
  /// Any thread: the sit-down asked for has ended and the rt loop is damping.
  bool shutdown_done() const noexcept { return shutdown_done_.load(std::memory_order_acquire); }
  /// Any thread: ValidatedCommand::id of the last command applied (0: none yet): once the rt
  /// loop has taken the intent the command made (a supervisor period or so after it arrived).
  std::uint64_t applied_command_id() const noexcept {
    return applied_command_id_.load(std::memory_order_acquire);
  }
  /// Any thread: ValidatedCommand::id of the last command not carried out because a direct stop
  /// superseded it (0: none yet).
  std::uint64_t superseded_command_id() const noexcept {
    return superseded_command_id_.load(std::memory_order_acquire);
  }

 private:
  void Apply(const ValidatedCommand& command, const DaemonState& state, OperatorIntent* intent);
  void FollowTarget(const DaemonState& state, OperatorIntent* intent);

  bool stand_on_start_;
  CommandQueue* commands_;
  bool started_ = false;
  std::uint64_t sit_down_sequence_ = 0;  // 0: no sit-down asked for yet
  bool target_active_ = false;           // a walk to target_W_ is in progress
  std::array<double, 2> target_W_{};
  std::uint64_t target_stops_seen_ = 0;   // OperatorIntent::stops_seen of the target's walk
  std::uint64_t pending_command_id_ = 0;  // applied once the rt loop takes pending_sequence_
  std::uint64_t pending_sequence_ = 0;
  std::atomic<bool> shutdown_requested_{false};
  std::atomic<bool> shutdown_done_{false};
  std::atomic<std::uint64_t> applied_command_id_{0};
  std::atomic<std::uint64_t> superseded_command_id_{0};
};

}  // namespace surefoot::daemon
