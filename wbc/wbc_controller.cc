#include "wbc/wbc_controller.h"

#include <chrono>

#include "model/algorithms.h"

namespace surefoot::wbc {

WbcController::WbcController(const model::RobotModel& model, const WbcControllerConfig& config)
    : config_(config),
      stand_(model, config.controller.stand_up, model::NominalStanceJoints(),
             -model::kGravity_W.z()),
      estimator_(model, config.controller.estimation, config.filter),
      wbc_(model, config.controller.wbc, config.wbc),
      modes_(model, config.balance) {
  hand_over_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::duration<double>(config.controller.stand_up.duration_s)) +
               config.settle;
}

void WbcController::Reset(const hal::RobotState& state) {
  start_ = state.stamp;
  wbc_active_ = false;
  stand_.Reset(state);
  estimator_.Reset(state, true);
}

void WbcController::Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                         hal::RobotCommand* command) {
  const std::array<bool, model::kNumLegs> all_stance{true, true, true, true};
  const estimation::EstimatedState& estimate =
      estimator_.Update(state, wbc_active_ ? modes_.planned_stance() : all_stance);
  if (!wbc_active_) {
    stand_.Step(t, state, command);
    if (t - start_ < hand_over_ || !estimate.valid) return;
    modes_.Start(estimate);
    wbc_active_ = true;
  }
  command->stamp = t;
  if (!estimate.valid) return;  // keep the previous torques for a cycle with a bad measurement
  const WbcReference& reference = modes_.Update(estimate, wbc_.output());
  const WbcOutput& output = wbc_.Update(estimate, reference);
  for (int j = 0; j < model::kNumJoints; ++j) {
    hal::JointCommand& joint = command->joints[static_cast<std::size_t>(j)];
    joint = hal::JointCommand{};
    joint.mode = hal::CommandMode::kTorque;
    joint.torque = output.tau[j];
  }
}

}  // namespace surefoot::wbc
