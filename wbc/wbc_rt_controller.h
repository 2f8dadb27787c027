#pragma once
/// @file
/// The WBC's rt-loop step as one part: estimation (estimation/estimator.h), the balance modes
/// (balance_modes.h) and the whole-body controller (whole_body_controller.h), from one
/// hal::RobotState to one hal::RobotCommand (joint torques, CommandMode::kTorque). The daemon's
/// RtCycle and the lock-step sim::WbcController (sim/wbc_controller.h) both run it. No simulator,
/// no threads, no clock of its own.

#include <array>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "hal/hardware.h"
#include "model/robot_model.h"
#include "wbc/balance_modes.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {

/// Estimation + modes + WBC: an identity (non-copyable; holds a reference to the model).
class WbcRtController {
 public:
  /// Takes every figure from `config` (config/controller.yaml): the estimation (with its
  /// base_state filter), wbc and balance sections, and gait.nominal_height_m as the stand height.
  /// Throws std::invalid_argument naming an out-of-range field. `model` must outlive the
  /// controller.
  WbcRtController(const model::RobotModel& model, const config::ControllerConfig& config);
  WbcRtController(const WbcRtController&) = delete;
  WbcRtController& operator=(const WbcRtController&) = delete;

  /// Restarts the estimator from `measured`, the robot standing on flat ground; not balancing.
  /// Real-time safe.
  void Reset(const hal::RobotState& measured);
  /// Keeps the estimator running (all legs planned in stance) while another controller acts.
  /// Real-time safe.
  void Observe(const hal::RobotState& measured);
  /// Starts balancing in stand mode from the current estimate; false (and not balancing) if the
  /// estimate is not valid. Real-time safe.
  bool Engage();
  /// Reset then Engage. Real-time safe.
  bool Start(const hal::RobotState& measured);
  /// Stops balancing (the estimator keeps running on Observe or Step).
  void Disengage() { engaged_ = false; }

  /// One rt cycle: estimation, then (when engaged) modes and WBC, writing every joint of
  /// `command` as a torque command. Returns false, leaving `command` untouched, when not engaged
  /// or when the measurement was not usable (a NaN, an invalid IMU). Real-time safe.
  bool Step(const hal::RobotState& measured, hal::RobotCommand* command);

  bool engaged() const { return engaged_; }
  const estimation::EstimatedState& estimate() const { return estimator_.estimate(); }
  const WbcOutput& output() const { return wbc_.output(); }
  BalanceModes& modes() { return modes_; }
  const BalanceModes& modes() const { return modes_; }
  const WholeBodyController& wbc() const { return wbc_; }

 private:
  estimation::Estimator estimator_;
  WholeBodyController wbc_;
  BalanceModes modes_;
  bool engaged_ = false;
};

}  // namespace surefoot::wbc
