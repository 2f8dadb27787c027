#include "daemon/sequencer.h"

namespace surefoot::daemon {

void Sequencer::Step(const DaemonState& state, OperatorIntent* intent) {
  auto issue = [intent](Request request) {
    ++intent->sequence;
    intent->request = request;
  };
  if (!started_) {
    started_ = true;
    if (stand_on_start_) issue(Request::kStand);
  }
  if (sit_down_sequence_ == 0 && shutdown_requested_.load(std::memory_order_acquire)) {
    issue(Request::kSitDown);
    sit_down_sequence_ = intent->sequence;
  }
  if (sit_down_sequence_ != 0 && state.applied_intent >= sit_down_sequence_ &&
      state.mode == ControlMode::kDamping) {
    shutdown_done_.store(true, std::memory_order_release);
  }
}

}  // namespace surefoot::daemon
