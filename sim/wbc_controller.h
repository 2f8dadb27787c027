#pragma once
/// @file
/// The WBC-driven controller for the lock-step scenario runner (sim/controller.h): it stands up
/// with the daemon's stand-up controller (daemon/stand_up_controller.h) and, once the robot
/// stands, hands over to wbc::WbcRtController (estimation + balance modes + WBC,
/// wbc/wbc_rt_controller.h), writing joint torques (CommandMode::kTorque). The estimator runs
/// from the first cycle on, so that the filter and the observer have settled at the hand-over.
/// A simulator adapter over daemon/ and wbc/, so it lives beside DaemonController in the
/// surefoot::sim_daemon library: the sim library itself, and wbc/, know neither.

#include <chrono>
#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "model/robot_model.h"
#include "daemon/stand_up_controller.h"
#include "sim/controller.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "wbc/balance_modes.h"
#include "wbc/wbc_rt_controller.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::sim {

/// Everything the WbcController is made of: a value.
struct WbcControllerConfig {
  /// stand_up for the stand-up; estimation, wbc, balance and gait.nominal_height_m for the WBC.
  config::ControllerConfig controller;
  /// Time after the stand-up's interpolation ends before the WBC takes over.
  std::chrono::nanoseconds settle{std::chrono::milliseconds(250)};
  /// Three-leg stances to perform, in order (a scenario's foot_lifts): each is requested at its
  /// start (time since Reset) or, if later, once the WBC stands; its foot is put down after
  /// `hold` in the hold phase.
  std::vector<FootLift> foot_lifts;
};

/// Stand-up, then WBC: an identity (non-copyable), as Controller is.
class WbcController final : public Controller {
 public:
  /// Validates every part (throws std::invalid_argument naming the field). `model` must outlive
  /// the controller.
  WbcController(const model::RobotModel& model, const WbcControllerConfig& config);

  void Reset(const hal::RobotState& state) override;
  /// Real-time: allocates nothing, throws nothing.
  void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
            hal::RobotCommand* command) override;
  std::string_view name() const override { return "wbc"; }
  ControllerActivity activity() const override;
  /// Foot lifts of the schedule begun so far.
  int foot_lifts_started() const { return static_cast<int>(next_lift_); }

  /// Whether the WBC has taken over from the stand controller.
  bool wbc_active() const { return rt_.engaged(); }
  const estimation::EstimatedState& estimate() const { return rt_.estimate(); }
  const wbc::WbcOutput& wbc_output() const { return rt_.output(); }
  wbc::BalanceModes& modes() { return rt_.modes(); }
  const wbc::BalanceModes& modes() const { return rt_.modes(); }
  const wbc::WholeBodyController& wbc() const { return rt_.wbc(); }

 private:
  daemon::StandUpController stand_;  // the daemon's staged stand-up, with gravity feed-forward
  daemon::JointArray q_stance_{};
  daemon::JointArray tau_stance_{};
  std::chrono::nanoseconds stand_duration_{0};
  wbc::WbcRtController rt_;
  void RunLiftSchedule(std::chrono::nanoseconds t);

  std::chrono::nanoseconds start_{0};
  std::chrono::nanoseconds hand_over_{0};
  std::chrono::nanoseconds engaged_at_{0};
  std::chrono::nanoseconds last_t_{0};
  std::chrono::nanoseconds height_change_{0};
  std::vector<FootLift> lifts_;
  std::size_t next_lift_ = 0;  // the next lift to request
  bool lift_active_ = false;   // lifts_[next_lift_ - 1] is in progress
  bool holding_ = false;
  std::chrono::nanoseconds hold_start_{0};
};

/// The ControllerFactory of `surefoot-sim run --controller wbc`: a WbcController from the run's
/// controller.yaml with the scenario's foot_lifts.
std::unique_ptr<Controller> MakeWbcController(const ControllerContext& context);

}  // namespace surefoot::sim
