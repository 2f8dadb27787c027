#pragma once
/// @file
/// The controller assembly of one rt cycle, the same under the real-time scheduler and under
/// lock-step: hal Read -> safety check -> controller -> safety filter -> hal Write. Until the WBC
/// exists the controller is the staged stand-up (StandUpController towards the nominal stance,
/// then hold), the controlled sit-down (towards DaemonConfig::sit_pose, then damping) and
/// damping.

#include <chrono>
#include <cstdint>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/daemon_state.h"
#include "daemon/safety_supervisor.h"
#include "daemon/stand_up_controller.h"
#include "hal/hardware.h"

namespace surefoot::daemon {

/// An identity (non-copyable): it drives one Hardware, which must outlive it.
class RtCycle {
 public:
  /// Throws std::invalid_argument, naming the field, the value and the allowed range, if the
  /// nominal stance or the sit pose lies outside the joint limits, stand_up.duration_s or the
  /// sit-down duration is not positive, or a config is otherwise invalid.
  RtCycle(hal::Hardware& hardware, const config::RobotConfig& robot,
          const config::ControllerConfig& controller, const DaemonConfig& daemon);
  RtCycle(const RtCycle&) = delete;
  RtCycle& operator=(const RtCycle&) = delete;

  /// Real-time: one cycle at time `now` (monotonic or simulated; it must advance). Acts on
  /// `intent` when its sequence changed; a change of `estops` (a count of e-stop requests)
  /// latches an e-stop. `timing` is copied into the state as the loop's timing so far.
  /// Precondition: the hardware is active.
  const DaemonState& Step(std::chrono::nanoseconds now, const OperatorIntent& intent,
                          std::uint64_t estops, const LoopTiming& timing);

  const DaemonState& state() const { return state_; }

 private:
  void Apply(Request request, std::chrono::nanoseconds now);

  hal::Hardware& hardware_;
  SafetySupervisor safety_;
  StandUpController stand_up_;
  JointArray nominal_stance_;
  JointArray sit_pose_;
  std::chrono::nanoseconds stand_up_duration_;
  std::chrono::nanoseconds sit_down_duration_;
  std::uint64_t seen_estops_ = 0;
  std::uint64_t seen_resets_ = 0;
  DaemonState state_;
};

}  // namespace surefoot::daemon
