#include "wbc/wbc_controller.h"

#include <chrono>

#include "model/algorithms.h"

namespace surefoot::wbc {

WbcController::WbcController(const model::RobotModel& model, const WbcControllerConfig& config)
    : stand_(config.controller.stand_up),
      stand_duration_(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(config.controller.stand_up.duration_s))),
      rt_(model, config.controller, config.rt) {
  const model::Vector12 q_stance = model::NominalStanceJoints();
  for (int j = 0; j < model::kNumJoints; ++j) q_stance_[static_cast<std::size_t>(j)] = q_stance[j];
  tau_stance_ = daemon::CalcStandingGravityTorques(model, q_stance_, -model::kGravity_W.z());
  hand_over_ = stand_duration_ + config.settle;
}

void WbcController::Reset(const hal::RobotState& state) {
  start_ = state.stamp;
  // Blend the feed-forward from none (lying or crouched) to the stance's gravity torques.
  stand_.Start(state, q_stance_, stand_duration_, state.stamp, {}, tau_stance_);
  rt_.Reset(state);
}

void WbcController::Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                         hal::RobotCommand* command) {
  if (rt_.engaged()) {
    // A cycle with an unusable measurement keeps the previous torques.
    rt_.Step(state, command);
    command->stamp = t;
    return;
  }
  rt_.Observe(state);
  stand_.Step(t, command);
  if (t - start_ >= hand_over_) rt_.Engage();
}

}  // namespace surefoot::wbc
