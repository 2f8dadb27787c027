#pragma once
/// @file
/// The staged stand-up (and sit-down) of the rt loop until the WBC exists: joint PD from the pose
/// measured at the start to a target pose (the nominal stance, or the sit pose) along a quintic
/// interpolation over a configurable time, then holding the target.

#include <array>
#include <chrono>

#include "config/controller_config.h"
#include "hal/hardware.h"

namespace surefoot::daemon {

using JointArray = std::array<double, hal::kNumJoints>;

/// A value (copyable). `Start` is cheap and real-time as well as `Step`.
class StandUpController {
 public:
  /// Throws std::invalid_argument naming the field ("stand_up.kp"), the value and the range if a
  /// gain is negative or not finite.
  explicit StandUpController(const config::StandUpConfig& config);

  /// Plans the move from `measured` to `target` (rad, Surefoot joint order) over `duration`,
  /// starting at `now`. Returns false and keeps the previous plan if a measured position is not
  /// finite (a joint not reporting: nothing safe to start from).
  bool Start(const hal::RobotState& measured, const JointArray& target,
             std::chrono::nanoseconds duration, std::chrono::nanoseconds now);

  /// Real-time: the PD command of time `now` (kPd, position and velocity along the plan, the
  /// config's kp and kd, no feed-forward torque). Precondition: a successful Start.
  void Step(std::chrono::nanoseconds now, hal::RobotCommand* command) const;

  /// True once the interpolation has reached the target (it holds from then on).
  bool Done(std::chrono::nanoseconds now) const { return now >= start_ + duration_; }

 private:
  double kp_;
  double kd_;
  JointArray from_{};
  JointArray to_{};
  std::chrono::nanoseconds start_{0};
  std::chrono::nanoseconds duration_{0};
};

}  // namespace surefoot::daemon
