#include "sim/daemon_controller.h"

namespace surefoot::sim {

DaemonController::DaemonController(const model::RobotModel& model,
                                   const config::RobotConfig& robot,
                                   const config::ControllerConfig& controller,
                                   double gravity_mps2, const daemon::DaemonConfig& daemon,
                                   std::optional<ScenarioWalk> walk)
    : robot_(robot),
      controller_(controller),
      daemon_(daemon),
      feed_forward_{daemon::CalcStandingGravityTorques(model, robot.nominal_stance, gravity_mps2),
                    daemon::CalcStandingGravityTorques(model, daemon.sit_pose, gravity_mps2)},
      periods_(daemon::PeriodsOf(controller.loops, daemon)),
      walk_(walk) {
  cycle_.emplace(robot_, controller_, daemon_, feed_forward_);  // validates now
  locomotion_.emplace(cycle_->model(), robot_, controller_);
}

void DaemonController::Reset(const hal::RobotState& /*state*/) {
  scheduler_.reset();
  cycle_.emplace(robot_, controller_, daemon_, feed_forward_);
  locomotion_.emplace(cycle_->model(), robot_, controller_);
  cycle_->AttachLocomotion(&*locomotion_);
  sequencer_.emplace(daemon_.stand_on_start, &commands_);
  walk_sent_ = false;
  // A fixed planning latency keeps runs repeatable bit for bit: one mpc period, the most a solve
  // may take on the robot for 100 Hz to hold.
  scheduler_.emplace(*cycle_, periods_, &*locomotion_, &*sequencer_, periods_.mpc);
}

void DaemonController::Command(const daemon::ValidatedCommand& command) {
  daemon::ValidatedCommand numbered = command;
  numbered.id = ++commands_sent_;
  commands_.Push(numbered);  // in order; a full queue (32 unapplied commands) drops it
}

void DaemonController::Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                            hal::RobotCommand* command) {
  const daemon::ControlMode mode = scheduler_->state().mode;
  if (walk_ && !walk_sent_ && t >= walk_->start &&
      (mode == daemon::ControlMode::kStanding || mode == daemon::ControlMode::kBalancing)) {
    daemon::ValidatedCommand walk;
    walk.kind = daemon::CommandKind::kWalk;
    walk.walk.probe = false;  // the MPC-only crawl: no probing state machine yet
    walk.walk.direction_B = walk_->direction_B;
    Command(walk);
    walk_sent_ = true;
  }
  *command = scheduler_->Tick(t, state).command;
}

std::unique_ptr<Controller> MakeDaemonController(const ControllerContext& context) {
  return std::make_unique<DaemonController>(context.model, context.robot, context.controller,
                                            context.gravity_mps2, daemon::DaemonConfig{},
                                            context.scenario.walk);
}

}  // namespace surefoot::sim
