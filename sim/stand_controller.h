#pragma once
/// @file
/// The stand controller: joint PD from the pose measured at Reset to the nominal stance over
/// `duration_s` (smoothstep), then hold. A gravity feed-forward torque, ramped in with the same
/// profile, carries the robot's weight at the nominal stance: the joint torques of the static
/// equilibrium with all four feet on flat ground (RNEA gravity terms minus J^T f, with the
/// least-norm foot forces that balance the base), so that the PD only corrects errors. A robot
/// that is already at the stance at Reset (every joint within kAlreadyStandingRad) is standing:
/// it gets the whole feed-forward at once, so that it does not sag while the ramp runs.

#include <chrono>

#include "config/controller_config.h"
#include "model/robot_model.h"
#include "sim/controller.h"

namespace surefoot::sim {

class StandController final : public Controller {
 public:
  static constexpr double kAlreadyStandingRad = 0.05;

  /// Throws std::invalid_argument if a figure of `config` is out of range (duration > 0, gains
  /// >= 0, all finite), naming the field and value. `q_nominal`: the stance, rad (Surefoot
  /// joint order). Computes the feed-forward once (allocates).
  StandController(const model::RobotModel& model, const config::StandUpConfig& config,
                  const model::Vector12& q_nominal, double gravity_mps2 = 9.81);

  void Reset(const hal::RobotState& state) override;
  void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
            hal::RobotCommand* command) override;
  std::string_view name() const override { return "stand"; }

  /// Joint torques that hold the nominal stance against gravity, N m.
  const model::Vector12& gravity_torques() const { return tau_gravity_; }
  const model::Vector12& q_nominal() const { return q_nominal_; }

 private:
  config::StandUpConfig config_;
  model::Vector12 q_nominal_;
  model::Vector12 q_start_ = model::Vector12::Zero();
  model::Vector12 tau_gravity_ = model::Vector12::Zero();
  std::chrono::nanoseconds t_start_{0};
  bool already_standing_ = false;
};

/// Static-equilibrium joint torques for `q` with the base upright and every foot on flat ground:
/// tau = h_joints - J_joints^T f, where f (3 per foot, in W) is the least-norm solution of
/// h_base = J_base^T f (h = CalcNonlinearEffects at rest, gravity `gravity_mps2`). Not real-time.
model::Vector12 CalcStandingGravityTorques(const model::RobotModel& model, const model::Vector12& q,
                                           double gravity_mps2);

}  // namespace surefoot::sim
