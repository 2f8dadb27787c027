#pragma once
/// @file
/// The WBC-driven controller for the lock-step scenario runner (sim/controller.h): it stands up
/// with the daemon's stand-up controller (daemon/stand_up_controller.h) and, once the robot stands, hands over to
/// WbcRtController (estimation + balance modes + WBC, wbc_rt_controller.h), writing joint torques
/// (CommandMode::kTorque). The estimator runs from the first cycle on, so that the filter and the
/// observer have settled at the hand-over.
/// Built as its own library (surefoot::wbc_controller) so that surefoot::wbc stays free of the
/// simulator.

#include <chrono>
#include <string_view>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "model/robot_model.h"
#include "sim/controller.h"
#include "daemon/stand_up_controller.h"
#include "wbc/balance_modes.h"
#include "wbc/wbc_rt_controller.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {

/// Everything the WbcController is made of: a value.
struct WbcControllerConfig {
  config::ControllerConfig controller;  ///< stand_up, estimation and wbc sections are used
  WbcRtSettings rt;
  /// Time after the stand-up's interpolation ends before the WBC takes over.
  std::chrono::nanoseconds settle{std::chrono::milliseconds(250)};
};

/// Stand-up, then WBC: an identity (non-copyable), as sim::Controller is.
class WbcController final : public sim::Controller {
 public:
  /// Validates every part (throws std::invalid_argument naming the field). `model` must outlive
  /// the controller.
  WbcController(const model::RobotModel& model, const WbcControllerConfig& config);

  void Reset(const hal::RobotState& state) override;
  /// Real-time: allocates nothing, throws nothing.
  void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
            hal::RobotCommand* command) override;
  std::string_view name() const override { return "wbc"; }

  /// Whether the WBC has taken over from the stand controller.
  bool wbc_active() const { return rt_.engaged(); }
  const estimation::EstimatedState& estimate() const { return rt_.estimate(); }
  const WbcOutput& wbc_output() const { return rt_.output(); }
  BalanceModes& modes() { return rt_.modes(); }
  const BalanceModes& modes() const { return rt_.modes(); }
  const WholeBodyController& wbc() const { return rt_.wbc(); }

 private:
  daemon::StandUpController stand_;  // the daemon's staged stand-up, with gravity feed-forward
  daemon::JointArray q_stance_{};
  daemon::JointArray tau_stance_{};
  std::chrono::nanoseconds stand_duration_{0};
  WbcRtController rt_;
  std::chrono::nanoseconds start_{0};
  std::chrono::nanoseconds hand_over_{0};
};

}  // namespace surefoot::wbc
