#pragma once
/// @file
/// The staged stand-up (and sit-down) of the rt loop until the WBC exists: joint PD from the pose
/// measured at the start to a target pose (the nominal stance, or the sit pose) along a quintic
/// interpolation over a configurable time, then holding the target. A gravity feed-forward torque,
/// blended with the same profile from the torque commanded at the start to the target pose's, carries
/// the robot's weight so that the PD only corrects errors: the joint torques of the static equilibrium
/// with all four feet on flat ground (CalcStandingGravityTorques). A robot already at the target at
/// Start (every joint within kAlreadyAtTargetRad) gets the target's whole feed-forward at once, so that
/// it does not sag while the blend runs.

#include <array>
#include <chrono>

#include "config/controller_config.h"
#include "hal/hardware.h"
#include "model/robot_model.h"

namespace surefoot::daemon {

using JointArray = std::array<double, hal::kNumJoints>;

/// Static-equilibrium joint torques (N m) for the joint pose `q` (rad) with the base upright and
/// every foot on flat ground: tau = h_joints - J_joints^T f, where f (3 per foot, in W) is the
/// least-norm solution of h_base = J_base^T f (h = CalcNonlinearEffects at rest, gravity
/// `gravity_mps2` along -z). Not real-time (allocates a RobotData).
JointArray CalcStandingGravityTorques(const model::RobotModel& model, const JointArray& q,
                                      double gravity_mps2);

/// The feed-forward torques of the two poses the rt loop moves to, N m (zero: no feed-forward).
struct StandTorques {
  JointArray stance{};  ///< at RobotConfig::nominal_stance
  JointArray sit{};     ///< at DaemonConfig::sit_pose
};

/// A value (copyable). `Start` is cheap and real-time as well as `Step`.
class StandUpController {
 public:
  static constexpr double kAlreadyAtTargetRad = 0.05;

  /// Throws std::invalid_argument naming the field ("stand_up.kp"), the value and the range if a
  /// gain is negative or not finite.
  explicit StandUpController(const config::StandUpConfig& config);

  /// Plans the move from `measured` to `target` (rad, Surefoot joint order) over `duration`,
  /// starting at `now`, with the feed-forward blended from `torque_from` to `torque_to` (N m).
  /// Returns false and keeps the previous plan if a measured position is not finite (a joint not
  /// reporting: nothing safe to start from).
  bool Start(const hal::RobotState& measured, const JointArray& target,
             std::chrono::nanoseconds duration, std::chrono::nanoseconds now,
             const JointArray& torque_from = {}, const JointArray& torque_to = {});

  /// As Start, but through `via` (rad) when the measured pose is nearer to `via` than to `target`
  /// (largest joint difference): the first third of `duration` moves to `via` with the feed-forward
  /// held at `torque_from`, the rest from `via` to `target` with it blended to `torque_to`. The
  /// stand-up passes through the sit pose this way: a robot lying on its belly with its legs
  /// splayed first gets its feet under its hips; the joint-space move straight to the stance from
  /// there tips it over, however slow (tests/sim/emulator_stand_up_test.cc).
  bool StartVia(const hal::RobotState& measured, const JointArray& via, const JointArray& target,
                std::chrono::nanoseconds duration, std::chrono::nanoseconds now,
                const JointArray& torque_from = {}, const JointArray& torque_to = {});

  /// Real-time: the PD command of time `now` (kPd, position and velocity along the plan, the
  /// config's kp and kd, the blended feed-forward torque). Precondition: a successful Start.
  void Step(std::chrono::nanoseconds now, hal::RobotCommand* command) const;

  /// True once the interpolation has reached the target (it holds from then on).
  bool Done(std::chrono::nanoseconds now) const { return now >= start_ + duration_; }

 private:
  double kp_;
  double kd_;
  JointArray from_{};
  JointArray via_{};  // equal to from_ when the plan has no via pose
  JointArray to_{};
  JointArray torque_from_{};
  JointArray torque_to_{};
  std::chrono::nanoseconds start_{0};
  std::chrono::nanoseconds duration_{0};
  std::chrono::nanoseconds via_duration_{0};  // the move to via_; zero: none
};

}  // namespace surefoot::daemon
