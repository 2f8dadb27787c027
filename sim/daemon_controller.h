#pragma once
/// @file
/// The daemon's controller assembly as a lock-step sim::Controller (library surefoot::sim_daemon,
/// which bridges sim/ and daemon/; the sim library itself knows no daemon): RtCycle (safety
/// supervisor, staged stand-up with gravity feed-forward, sit-down, damping) with the daemon's
/// Sequencer on the supervisor slot and Locomotion (the crawl MPC) on the planning slot, run by
/// daemon::LockStepScheduler in simulated time, so that a headless run uses the same components
/// as surefootd. Each MPC solution takes effect one mpc period after the state it was solved on.

#include <chrono>
#include <memory>
#include <optional>
#include <string_view>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/locomotion.h"
#include "daemon/lockstep_scheduler.h"
#include "daemon/rt_cycle.h"
#include "daemon/sequencer.h"
#include "model/robot_model.h"
#include "sim/controller.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"

namespace surefoot::sim {

/// An identity (non-copyable).
class DaemonController final : public Controller {
 public:
  /// Computes the stance and sit-pose feed-forward from `model` (gravity `gravity_mps2`). Throws
  /// std::invalid_argument as daemon::RtCycle does for an invalid configuration.
  /// `walk`: the operator's walk to command (a scenario's `walk`), none if empty.
  DaemonController(const model::RobotModel& model, const config::RobotConfig& robot,
                   const config::ControllerConfig& controller, double gravity_mps2,
                   const daemon::DaemonConfig& daemon = {},
                   std::optional<ScenarioWalk> walk = std::nullopt);

  /// Starts a fresh controller (damping, then the stand-up the Sequencer asks for at once).
  void Reset(const hal::RobotState& state) override;
  void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
            hal::RobotCommand* command) override;
  /// An operator's command, as the DDS bridge would hand it on once validated (the caller
  /// validates: daemon::CommandValidator); the Sequencer applies it at its next step. Commands
  /// given between two supervisor steps: the latest wins, as with the bridge.
  void Command(const daemon::ValidatedCommand& command);
  std::string_view name() const override { return "daemon"; }

  /// The rt cycle's state after the last Step. Precondition: Reset was called.
  const daemon::DaemonState& state() const { return scheduler_->state(); }
  const daemon::StandTorques& feed_forward() const { return feed_forward_; }

 private:
  config::RobotConfig robot_;
  config::ControllerConfig controller_;
  daemon::DaemonConfig daemon_;
  daemon::StandTorques feed_forward_;
  daemon::SchedulerPeriods periods_;
  std::optional<daemon::RtCycle> cycle_;
  std::optional<daemon::Locomotion> locomotion_;
  daemon::CommandQueue commands_;
  std::uint64_t commands_sent_ = 0;
  std::optional<ScenarioWalk> walk_;
  bool walk_sent_ = false;
  std::optional<daemon::Sequencer> sequencer_;
  std::optional<daemon::LockStepScheduler> scheduler_;
};

/// The ControllerFactory of `surefoot-sim run` (--controller daemon): a DaemonController.
std::unique_ptr<Controller> MakeDaemonController(const ControllerContext& context);

}  // namespace surefoot::sim
