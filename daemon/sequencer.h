#pragma once
/// @file
/// The supervisor loop's work until the probing state machine exists: the daemon's own sequence.
/// Stand up once the loop runs (if asked to), and on shutdown sit down (or stay damping), then
/// tell the main thread that the robot is safe.

#include <atomic>
#include <cstdint>

#include "daemon/components.h"

namespace surefoot::daemon {

/// An identity. `Step` runs on the supervisor thread; the other calls are for any thread.
class Sequencer final : public SupervisorComponent {
 public:
  explicit Sequencer(bool stand_on_start) : stand_on_start_(stand_on_start) {}

  void Step(const DaemonState& state, OperatorIntent* intent) override;

  /// Any thread: asks for the controlled sit-down (damping if the robot is not up).
  void RequestShutdown() noexcept { shutdown_requested_.store(true, std::memory_order_release); }
  /// Any thread: the sit-down asked for has ended and the rt loop is damping.
  bool shutdown_done() const noexcept { return shutdown_done_.load(std::memory_order_acquire); }

 private:
  bool stand_on_start_;
  bool started_ = false;
  std::uint64_t sit_down_sequence_ = 0;  // 0: no sit-down asked for yet
  std::atomic<bool> shutdown_requested_{false};
  std::atomic<bool> shutdown_done_{false};
};

}  // namespace surefoot::daemon
