#include "sim/wbc_controller.h"

#include <chrono>

#include "model/algorithms.h"

namespace surefoot::sim {
namespace {

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

WbcController::WbcController(const model::RobotModel& model, const WbcControllerConfig& config)
    : stand_(config.controller.stand_up),
      stand_duration_(Seconds(config.controller.stand_up.duration_s)),
      rt_(model, config.controller),
      height_change_(Seconds(config.controller.balance.height_change_duration_s)),
      lifts_(config.foot_lifts) {
  const model::Vector12 q_stance = model::NominalStanceJoints();
  for (int j = 0; j < model::kNumJoints; ++j) q_stance_[static_cast<std::size_t>(j)] = q_stance[j];
  tau_stance_ = daemon::CalcStandingGravityTorques(model, q_stance_, -model::kGravity_W.z());
  hand_over_ = stand_duration_ + config.settle;
}

void WbcController::Reset(const hal::RobotState& state) {
  start_ = state.stamp;
  last_t_ = state.stamp;
  next_lift_ = 0;
  lift_active_ = false;
  holding_ = false;
  // Blend the feed-forward from none (lying or crouched) to the stance's gravity torques.
  stand_.Start(state, q_stance_, stand_duration_, state.stamp, {}, tau_stance_);
  rt_.Reset(state);
}

void WbcController::RunLiftSchedule(std::chrono::nanoseconds t) {
  wbc::BalanceModes& modes = rt_.modes();
  if (lift_active_) {
    if (modes.mode() == wbc::WbcMode::kStand) {
      lift_active_ = false;  // put down and back in the stand
    } else if (modes.phase() == wbc::LiftPhase::kHold) {
      if (!holding_) {
        holding_ = true;
        hold_start_ = t;
      } else if (t - hold_start_ >= lifts_[next_lift_ - 1].hold) {
        modes.RequestPutDown();
      }
    }
    return;
  }
  // The next lift waits for its start and for the stand height to be reached.
  if (next_lift_ < lifts_.size() && modes.mode() == wbc::WbcMode::kStand &&
      t - start_ >= lifts_[next_lift_].start && t - engaged_at_ >= height_change_ &&
      modes.RequestLiftFoot(lifts_[next_lift_].leg)) {
    ++next_lift_;
    lift_active_ = true;
    holding_ = false;
  }
}

void WbcController::Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                         hal::RobotCommand* command) {
  last_t_ = t;
  if (rt_.engaged()) {
    RunLiftSchedule(t);
    // A cycle with an unusable measurement keeps the previous torques.
    rt_.Step(state, command);
    command->stamp = t;
    return;
  }
  rt_.Observe(state);
  stand_.Step(t, command);
  if (t - start_ >= hand_over_ && rt_.Engage()) engaged_at_ = t;
}

ControllerActivity WbcController::activity() const {
  ControllerActivity a;
  a.balancing = rt_.engaged();
  if (!a.balancing) return a;
  const wbc::BalanceModes& modes = rt_.modes();
  a.stand_height_m = modes.stand_height_m();
  a.standing = modes.mode() == wbc::WbcMode::kStand && last_t_ - engaged_at_ >= height_change_;
  if (modes.mode() == wbc::WbcMode::kThreeLegStance) {
    a.lifted_leg = modes.lifted_leg();
    const wbc::LiftPhase phase = modes.phase();
    a.foot_up = phase == wbc::LiftPhase::kLift || phase == wbc::LiftPhase::kHold ||
                phase == wbc::LiftPhase::kLower;
    a.foot_held = phase == wbc::LiftPhase::kHold;
  }
  return a;
}

std::unique_ptr<Controller> MakeWbcController(const ControllerContext& context) {
  WbcControllerConfig config;
  config.controller = context.controller;
  config.foot_lifts = context.scenario.foot_lifts;
  return std::make_unique<WbcController>(context.model, config);
}

}  // namespace surefoot::sim
