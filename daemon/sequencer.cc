#include "daemon/sequencer.h"

#include <algorithm>
#include <cmath>

namespace surefoot::daemon {
namespace {

void Issue(Request request, std::uint64_t stops_seen, OperatorIntent* intent) {
  ++intent->sequence;
  intent->request = request;
  intent->stops_seen = stops_seen;
}

constexpr std::uint64_t kNeverSuperseded = ~std::uint64_t{0};

// The unit direction, in the base heading frame, from the estimated base to `target_W`; false
// when there is no valid estimate or the target is reached.
bool AimAt(const DaemonState& state, const std::array<double, 2>& target_W,
           std::array<double, 2>* direction_B) {
  if (!state.estimate.valid) return false;
  const double dx = target_W[0] - state.estimate.p_WB[0];
  const double dy = target_W[1] - state.estimate.p_WB[1];
  const double distance = std::hypot(dx, dy);
  if (distance < Sequencer::kTargetTolerance_m) return false;
  const auto& q = state.estimate.quaternion_WB;  // (w, x, y, z)
  const double yaw = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  *direction_B = {(c * dx + s * dy) / distance, (-s * dx + c * dy) / distance};
  return true;
}

}  // namespace

OperatorMode OperatorModeOf(const DaemonState& state) {
  if (state.safety.damping) return OperatorMode::kFault;
  switch (state.mode) {
    case ControlMode::kWalking: {
      // A probing walk returning a foot to its safe foothold (asked for, or because every
      // alternative failed) is RETURNING_SAFE; then it stops.
      bool returning = state.walk.return_safe;
      for (std::uint8_t phase : state.walk.probing.phase) returning = returning || phase == 9;
      if (state.walk.probe && returning) return OperatorMode::kReturningSafe;
      return state.walk.stopping ? OperatorMode::kStopping : OperatorMode::kWalking;
    }
    case ControlMode::kDamping: return OperatorMode::kDamped;
    case ControlMode::kStandingUp: return OperatorMode::kStandingUp;
    case ControlMode::kStanding:
    case ControlMode::kBalancing:  // standing, balanced by the WBC
      return OperatorMode::kStanding;
    case ControlMode::kSittingDown: return OperatorMode::kSittingDown;
  }
  return OperatorMode::kFault;
}

void Sequencer::Apply(const ValidatedCommand& command, const DaemonState& state,
                      OperatorIntent* intent) {
  const std::uint64_t stops = command.stops_seen;
  if (command.kind != CommandKind::kWalk) target_active_ = false;
  switch (command.kind) {
    case CommandKind::kStand:
    case CommandKind::kStop:
      Issue(Request::kStand, stops, intent);
      break;
    case CommandKind::kWalk:
      target_active_ = command.walk.goal == GoalKind::kTarget;
      target_W_ = command.walk.target_W;
      target_stops_seen_ = stops;
      intent->walk_probe = command.walk.probe;
      intent->walk_use_map = command.walk.use_map;
      intent->walk_speed = command.walk.speed;
      if (target_active_) {
        if (!AimAt(state, target_W_, &intent->walk_direction_B)) {
          target_active_ = false;  // there already (or no estimate yet): stand
          Issue(Request::kStand, stops, intent);
          break;
        }
      } else {
        intent->walk_direction_B = command.walk.direction_B;
      }
      Issue(Request::kWalk, stops, intent);
      break;
    case CommandKind::kDamp:
      if (state.mode == ControlMode::kStandingUp || state.mode == ControlMode::kStanding ||
          state.mode == ControlMode::kBalancing || state.mode == ControlMode::kWalking) {
        Issue(Request::kSitDown, stops, intent);
      } else if (state.mode == ControlMode::kDamping) {
        Issue(Request::kDamp, stops, intent);
      } else {
        Issue(Request::kNone, stops, intent);  // sitting down already
      }
      break;
    case CommandKind::kReset:
      // With an intent of its own, so that the command counts as taken only once the rt loop
      // has seen the reset.
      ++intent->resets;
      Issue(Request::kNone, stops, intent);
      break;
    case CommandKind::kReturnSafe:
      Issue(Request::kReturnSafe, stops, intent);
      break;
    case CommandKind::kEStop:  // latched through RtScheduler::RequestEStop already
      Issue(Request::kNone, stops, intent);
      break;
  }
  pending_command_id_ = command.id;
  pending_sequence_ = intent->sequence;
}

void Sequencer::FollowTarget(const DaemonState& state, OperatorIntent* intent) {
  if (state.mode != ControlMode::kWalking || state.walk.stopping ||
      state.stops_taken > target_stops_seen_) {
    target_active_ = false;  // the walk ended otherwise (a fault, a fallback, another command)
    return;
  }
  std::array<double, 2> direction{};
  if (!AimAt(state, target_W_, &direction)) {
    target_active_ = false;
    Issue(Request::kStand, target_stops_seen_, intent);  // arrived: stop, and stand there
    return;
  }
  // Re-aim when the heading to the target has turned by more than kReaim_rad.
  const auto& now = intent->walk_direction_B;
  const double turn = std::acos(std::clamp(now[0] * direction[0] + now[1] * direction[1], -1.0, 1.0));
  if (turn > kReaim_rad) {
    intent->walk_direction_B = direction;
    Issue(Request::kWalk, target_stops_seen_, intent);
  }
}

void Sequencer::Step(const DaemonState& state, OperatorIntent* intent) {
  if (!started_) {
    started_ = true;
    if (stand_on_start_) Issue(Request::kStand, state.stops_taken, intent);
  }
  const bool shutting_down = shutdown_requested_.load(std::memory_order_acquire);
  // The outcome of the command in progress, once the rt loop took its intent.
  if (pending_command_id_ != 0 && state.applied_intent >= pending_sequence_) {
    if (state.superseded_intent == pending_sequence_) {
      superseded_command_id_.store(pending_command_id_, std::memory_order_release);
      target_active_ = false;
    } else {
      applied_command_id_.store(pending_command_id_, std::memory_order_release);
    }
    pending_command_id_ = 0;
  }
  ValidatedCommand command;
  if (pending_command_id_ == 0 && commands_ != nullptr && !shutting_down &&
      commands_->Pop(&command)) {
    if (command.stops_seen < state.stops_taken) {
      // A direct stop the bridge asked for after validating it has taken effect already.
      superseded_command_id_.store(command.id, std::memory_order_release);
    } else {
      Apply(command, state, intent);
    }
  }
  if (target_active_ && state.applied_intent >= intent->sequence) FollowTarget(state, intent);
  if (sit_down_sequence_ == 0 && shutting_down) {
    Issue(Request::kSitDown, kNeverSuperseded, intent);
    sit_down_sequence_ = intent->sequence;
  }
  if (sit_down_sequence_ != 0 && state.applied_intent >= sit_down_sequence_ &&
      state.mode == ControlMode::kDamping) {
    shutdown_done_.store(true, std::memory_order_release);
  }
}

}  // namespace surefoot::daemon
