#include "daemon/sequencer.h"

namespace surefoot::daemon {
namespace {

void Issue(Request request, OperatorIntent* intent) {
  ++intent->sequence;
  intent->request = request;
}

}  // namespace

OperatorMode OperatorModeOf(const DaemonState& state) {
  if (state.safety.damping) return OperatorMode::kFault;
  switch (state.mode) {
    case ControlMode::kWalking:
      return state.walk.stopping ? OperatorMode::kStopping : OperatorMode::kWalking;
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
  switch (command.kind) {
    case CommandKind::kStand:
    case CommandKind::kStop:
      Issue(Request::kStand, intent);
      break;
    case CommandKind::kWalk:
      intent->walk_direction_B = command.walk.direction_B;
      Issue(Request::kWalk, intent);
      break;
    case CommandKind::kDamp:
      if (state.mode == ControlMode::kStandingUp || state.mode == ControlMode::kStanding ||
          state.mode == ControlMode::kBalancing || state.mode == ControlMode::kWalking) {
        Issue(Request::kSitDown, intent);
      } else if (state.mode == ControlMode::kDamping) {
        Issue(Request::kDamp, intent);
      }
      break;
    case CommandKind::kReset:
      ++intent->resets;
      break;
    case CommandKind::kEStop:
    case CommandKind::kReturnSafe:
      break;
  }
  pending_command_id_ = command.id;
  pending_sequence_ = intent->sequence;
}

void Sequencer::Step(const DaemonState& state, OperatorIntent* intent) {
  if (!started_) {
    started_ = true;
    if (stand_on_start_) Issue(Request::kStand, intent);
  }
  const bool shutting_down = shutdown_requested_.load(std::memory_order_acquire);
  if (commands_ != nullptr && commands_->Fetch() && !shutting_down) {
    Apply(commands_->latest(), state, intent);
  }
  if (pending_command_id_ != 0 && state.applied_intent >= pending_sequence_) {
    applied_command_id_.store(pending_command_id_, std::memory_order_release);
    pending_command_id_ = 0;
  }
  if (sit_down_sequence_ == 0 && shutting_down) {
    Issue(Request::kSitDown, intent);
    sit_down_sequence_ = intent->sequence;
  }
  if (sit_down_sequence_ != 0 && state.applied_intent >= sit_down_sequence_ &&
      state.mode == ControlMode::kDamping) {
    shutdown_done_.store(true, std::memory_order_release);
  }
}

}  // namespace surefoot::daemon
