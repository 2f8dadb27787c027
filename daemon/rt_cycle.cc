#include "daemon/rt_cycle.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace surefoot::daemon {
namespace {

// Throws if `pose` (named `field`) leaves the joint limits of `robot`.
void RequireInsideLimits(const config::RobotConfig& robot, const JointArray& pose,
                         const char* field) {
  for (std::size_t j = 0; j < pose.size(); ++j) {
    const auto& joint = robot.joints[j];
    if (pose[j] >= joint.lower && pose[j] <= joint.upper) continue;
    std::ostringstream message;
    message << field << "[" << j << "] = " << pose[j] << " rad is outside the limits of joint "
            << j << (joint.name.empty() ? "" : " (" + joint.name + ")") << ": [" << joint.lower
            << ", " << joint.upper << "]";
    throw std::invalid_argument(message.str());
  }
}

std::chrono::nanoseconds PositiveSeconds(double seconds, const char* field) {
  if (!(seconds > 0.0 && std::isfinite(seconds))) {
    std::ostringstream message;
    message << field << " = " << seconds << " is out of range: > 0 s";
    throw std::invalid_argument(message.str());
  }
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(seconds));
}

}  // namespace

std::string_view ToString(ControlMode mode) {
  switch (mode) {
    case ControlMode::kDamping: return "damping";
    case ControlMode::kStandingUp: return "standing up";
    case ControlMode::kStanding: return "standing";
    case ControlMode::kSittingDown: return "sitting down";
    case ControlMode::kBalancing: return "balancing";
  }
  return "unknown";
}

std::string_view ToString(Request request) {
  switch (request) {
    case Request::kNone: return "none";
    case Request::kDamp: return "damp";
    case Request::kStand: return "stand";
    case Request::kSitDown: return "sit down";
    case Request::kBalance: return "balance";
  }
  return "unknown";
}

RtCycle::RtCycle(const config::RobotConfig& robot, const config::ControllerConfig& controller,
                 const DaemonConfig& daemon, const StandTorques& feed_forward)
    : safety_(robot, daemon.safety, controller.stand_up.damping_kd),
      stand_up_(controller.stand_up),
      model_(model::RobotModel::LoadFromFile(robot.urdf)),
      balance_(model_, controller),
      nominal_stance_(robot.nominal_stance),
      sit_pose_(daemon.sit_pose),
      feed_forward_(feed_forward),
      stand_up_duration_(PositiveSeconds(controller.stand_up.duration_s, "stand_up.duration_s")),
      sit_down_duration_(daemon.sit_down_duration) {
  ValidateDaemonConfig(daemon);
  // The nominal stance is checked by LoadRobotConfig; the sit pose is the daemon's own.
  RequireInsideLimits(robot, sit_pose_, "daemon.sit_pose");
}

void RtCycle::Apply(Request request, std::chrono::nanoseconds now) {
  const bool up = state_.mode == ControlMode::kStandingUp || state_.mode == ControlMode::kStanding ||
                  state_.mode == ControlMode::kBalancing;
  switch (request) {
    case Request::kNone:
      break;
    case Request::kDamp:
      state_.mode = ControlMode::kDamping;
      break;
    case Request::kStand:
      // From damping: no torque is commanded yet, so the feed-forward ramps in from zero. A
      // robot lying down gets its feet under its hips (the sit pose) first.
      if (!up && stand_up_.StartVia(state_.measured, sit_pose_, nominal_stance_,
                                    stand_up_duration_, now, JointArray{}, feed_forward_.stance)) {
        state_.mode = ControlMode::kStandingUp;
      }
      break;
    case Request::kBalance:
      if (state_.mode == ControlMode::kStanding && balance_.Start(state_.measured)) {
        state_.mode = ControlMode::kBalancing;
      }
      break;
    case Request::kSitDown:
      if (up) {
        balance_.Disengage();
        state_.mode = stand_up_.Start(state_.measured, sit_pose_, sit_down_duration_, now,
                                      feed_forward_.stance, feed_forward_.sit)
                          ? ControlMode::kSittingDown
                          : ControlMode::kDamping;
      }
      break;
  }
}

const DaemonState& RtCycle::Step(std::chrono::nanoseconds now, const hal::RobotState& measured,
                                 hal::CycleStatus read_status, const OperatorIntent& intent,
                                 std::uint64_t estops, const LoopTiming& timing) {
  ++state_.cycle;
  state_.time = now;
  state_.timing = timing;
  state_.measured = measured;
  state_.read_status = read_status;

  const SafetyRequests requests{estops != seen_estops_, intent.resets != seen_resets_};
  seen_estops_ = estops;
  seen_resets_ = intent.resets;
  // state_.write_status still holds the previous cycle's Write result here.
  const SafetyStatus& safety =
      safety_.Check(state_.measured, state_.read_status, state_.write_status, requests);

  const bool new_request = intent.sequence != state_.applied_intent;
  state_.applied_intent = intent.sequence;
  if (safety.damping) {
    state_.mode = ControlMode::kDamping;  // requests made during a fault are dropped
  } else if (new_request) {
    Apply(intent.request, now);
  }
  if (state_.mode == ControlMode::kStandingUp && stand_up_.Done(now)) {
    state_.mode = ControlMode::kStanding;
  } else if (state_.mode == ControlMode::kSittingDown && stand_up_.Done(now)) {
    state_.mode = ControlMode::kDamping;
  }

  if (state_.mode != ControlMode::kBalancing) balance_.Disengage();
  if (state_.mode == ControlMode::kDamping) {
    state_.command = safety_.damping_command();
  } else if (state_.mode != ControlMode::kBalancing ||
             !balance_.Step(state_.measured, &state_.command)) {
    // Standing up, holding, sitting down, or a WBC cycle without a usable measurement.
    stand_up_.Step(now, &state_.command);
  }
  state_.command.stamp = now;
  state_.safety = safety_.Filter(&state_.command);
  if (state_.safety.damping) state_.mode = ControlMode::kDamping;  // a bad command latched
  return state_;
}

const DaemonState& RunHalCycle(hal::Hardware& hardware, hal::RobotState* measured, RtCycle& cycle,
                               std::chrono::nanoseconds now, const OperatorIntent& intent,
                               std::uint64_t estops, const LoopTiming& timing) {
  const hal::CycleStatus read_status = hardware.Read(measured);
  const DaemonState& state = cycle.Step(now, *measured, read_status, intent, estops, timing);
  cycle.RecordWrite(hardware.Write(state.command));
  return state;
}

}  // namespace surefoot::daemon
