#include "wbc/wbc_rt_controller.h"

namespace surefoot::wbc {
namespace {

constexpr std::array<bool, model::kNumLegs> kAllStance{true, true, true, true};

}  // namespace

WbcRtController::WbcRtController(const model::RobotModel& model,
                                 const config::ControllerConfig& config)
    : estimator_(model, config.estimation),
      wbc_(model, config.wbc),
      modes_(model, config.balance, config.gait.nominal_height_m) {}

void WbcRtController::Reset(const hal::RobotState& measured) {
  engaged_ = false;
  estimator_.Reset(measured, true);
}

void WbcRtController::Observe(const hal::RobotState& measured) {
  estimator_.Update(measured, kAllStance);
}

bool WbcRtController::Engage() {
  if (!estimator_.estimate().valid) return false;
  modes_.Start(estimator_.estimate());
  engaged_ = true;
  return true;
}

bool WbcRtController::Start(const hal::RobotState& measured) {
  Reset(measured);
  return Engage();
}

bool WbcRtController::Step(const hal::RobotState& measured, hal::RobotCommand* command) {
  const estimation::EstimatedState& estimate =
      estimator_.Update(measured, engaged_ ? modes_.planned_stance() : kAllStance);
  if (!engaged_ || !estimate.valid) return false;
  const WbcOutput& output = wbc_.Update(estimate, modes_.Update(estimate, wbc_.output()));
  command->stamp = measured.stamp;
  for (int j = 0; j < model::kNumJoints; ++j) {
    hal::JointCommand& joint = command->joints[static_cast<std::size_t>(j)];
    joint = hal::JointCommand{};
    joint.mode = hal::CommandMode::kTorque;
    joint.torque = output.tau[j];
  }
  return true;
}

}  // namespace surefoot::wbc
