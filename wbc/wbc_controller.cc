#include "wbc/wbc_controller.h"

#include <chrono>

#include "model/algorithms.h"

namespace surefoot::wbc {

WbcController::WbcController(const model::RobotModel& model, const WbcControllerConfig& config)
    : stand_(model, config.controller.stand_up, model::NominalStanceJoints(),
             -model::kGravity_W.z()),
      rt_(model, config.controller, config.rt) {
  hand_over_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::duration<double>(config.controller.stand_up.duration_s)) +
               config.settle;
}

void WbcController::Reset(const hal::RobotState& state) {
  start_ = state.stamp;
  stand_.Reset(state);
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
  stand_.Step(t, state, command);
  if (t - start_ >= hand_over_) rt_.Engage();
}

}  // namespace surefoot::wbc
