#pragma once
/// @file
/// The controller assembly of one rt cycle, the same under the real-time scheduler and under
/// lock-step: a pure step from the cycle's measurement to its command (safety check ->
/// controller -> safety filter); `RunHalCycle` wires it between hal Read and hal Write. The
/// controller is the staged stand-up (StandUpController towards the nominal stance, then hold),
/// the controlled sit-down (towards DaemonConfig::sit_pose, then damping), damping, and, on
/// Request::kBalance from standing (or at once when the stand-up ends, with
/// DaemonConfig::balance_after_stand_up), the WBC (wbc::WbcRtController: estimation, balance modes,
/// whole-body control), and, on Request::kWalk with a Locomotion attached, the WBC tracking the
/// mpc loop's latest solution (wbc::MakeTrackingReference). A cycle whose measurement the WBC
/// cannot use holds the nominal stance.
///
/// Walking falls back to the WBC's stand (ControlMode::kBalancing, WalkState::fallbacks counted)
/// when the mpc loop's solution is unusable (mpc::IsUsable false), older than
/// DaemonConfig::mpc_max_age, or when no solution of the walk arrives within
/// DaemonConfig::mpc_first_solution_timeout. A stop (Request::kStand while walking) ends once the
/// plan has no swing left.

#include <chrono>
#include <cstdint>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/daemon_state.h"
#include "daemon/locomotion.h"
#include "daemon/safety_supervisor.h"
#include "daemon/stand_up_controller.h"
#include "hal/hardware.h"
#include "model/robot_model.h"
#include "wbc/policy_reference.h"
#include "wbc/wbc_rt_controller.h"

namespace surefoot::daemon {

/// An identity (non-copyable): the controller's state from cycle to cycle.
class RtCycle {
 public:
  /// Throws std::invalid_argument, naming the field, the value and the allowed range, if the
  /// sit pose lies outside the joint limits, stand_up.duration_s or the sit-down duration is not
  /// positive, or a config is otherwise invalid; std::runtime_error naming the file if the URDF
  /// of `robot` (for the WBC's model) cannot be loaded.
  /// `feed_forward`: the gravity torques of the stance and the sit pose (CalcStandingGravityTorques);
  /// zero = joint PD alone.
  RtCycle(const config::RobotConfig& robot, const config::ControllerConfig& controller,
          const DaemonConfig& daemon, const StandTorques& feed_forward = {});
  RtCycle(const RtCycle&) = delete;
  RtCycle& operator=(const RtCycle&) = delete;

  /// Real-time: one cycle at time `now` (monotonic or simulated; it must advance) on the
  /// `measured` state that hal Read returned with `read_status`. Acts on `intent` when its
  /// sequence changed; a change of `estops` (a count of e-stop requests) latches an e-stop.
  /// `timing` is copied into the state as the loop's timing so far. The command to write is
  /// `state().command`.
  const DaemonState& Step(std::chrono::nanoseconds now, const hal::RobotState& measured,
                          hal::CycleStatus read_status, const OperatorIntent& intent,
                          std::uint64_t estops, const LoopTiming& timing);
  /// Real-time: hal Write's result for this cycle's command (judged by the next cycle).
  void RecordWrite(hal::CycleStatus status) { state_.write_status = status; }
  /// Real-time: the count of direct stop requests (RtScheduler::RequestStop) for the next Step:
  /// a change is taken before the cycle's intent (so a stop is never overtaken by a request the
  /// supervisor made before it): a walk ends its swing in progress, then stands
  /// (DaemonState::stops_taken, stop_cycle); in any other mode it changes nothing.
  void SetStopRequests(std::uint64_t stops) noexcept { stop_requests_ = stops; }

  /// The mpc loop's part whose solutions kWalk tracks (null: walk requests are ignored). It must
  /// outlive the cycle. Call before the first Step.
  void AttachLocomotion(Locomotion* locomotion) { locomotion_ = locomotion; }
  /// The model the WBC runs on (for building a Locomotion on the same one).
  const model::RobotModel& model() const { return model_; }

  const DaemonState& state() const { return state_; }
  /// The WBC part (its estimate, output and balance modes), for telemetry and tests.
  const wbc::WbcRtController& balance() const { return balance_; }
  wbc::WbcRtController& balance() { return balance_; }

 private:
  void Apply(const OperatorIntent& intent, std::chrono::nanoseconds now);
  void StartWalk(const OperatorIntent& intent, std::chrono::nanoseconds now);
  void UpdateWalk(std::chrono::nanoseconds now);
  void EndWalk(bool fallback);

  SafetySupervisor safety_;
  StandUpController stand_up_;
  model::RobotModel model_;  // before balance_, which refers to it
  wbc::WbcRtController balance_;
  JointArray nominal_stance_;
  JointArray sit_pose_;
  StandTorques feed_forward_;
  bool balance_after_stand_up_;
  std::chrono::nanoseconds stand_up_duration_;
  std::chrono::nanoseconds sit_down_duration_;
  std::uint64_t seen_estops_ = 0;
  std::uint64_t seen_resets_ = 0;
  Locomotion* locomotion_ = nullptr;
  std::chrono::nanoseconds mpc_max_age_;
  std::chrono::nanoseconds mpc_first_solution_timeout_;
  std::uint64_t stop_requests_ = 0;
  std::chrono::nanoseconds walk_started_{0};
  wbc::TrackingReferenceSettings track_settings_;
  wbc::WbcReference track_reference_;
  DaemonState state_;
};

/// Real-time: one cycle on real hardware: hal Read into `*measured` (a buffer of the caller's),
/// RtCycle::Step, hal Write of the command, RtCycle::RecordWrite. Precondition: the hardware is
/// active.
const DaemonState& RunHalCycle(hal::Hardware& hardware, hal::RobotState* measured, RtCycle& cycle,
                               std::chrono::nanoseconds now, const OperatorIntent& intent,
                               std::uint64_t estops, const LoopTiming& timing);

}  // namespace surefoot::daemon
