#pragma once
/// @file
/// hal::Hardware over a Simulation paced by the wall clock, for `surefootd --hal sim`: each Read,
/// on the caller's (the rt) thread, first steps the world at its own rate (1 kHz physics) up to the
/// wall-clock time elapsed since Configure, then samples the sensors; Write latches the command that
/// the motor model executes at every physics step until the next Write. Lifecycle calls go to the
/// Simulation's SimHardware.
///
/// A machine too slow for real time would make the world fall ever further behind: each Read steps
/// at most `max_step_per_read` of simulated time and drops the rest of the backlog (the world runs
/// slower than the wall clock instead of stalling the rt loop), counted in `dropped()`.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "hal/hardware.h"
#include "sim/simulation.h"

namespace surefoot::sim {

/// An identity (non-copyable). `sim` must outlive it; nothing else may step `sim` meanwhile.
class PacedSimHardware final : public hal::Hardware {
 public:
  /// The wall clock: nanoseconds on a monotonic clock.
  using Clock = std::function<std::chrono::nanoseconds()>;

  /// `clock` defaults to CLOCK_MONOTONIC. Precondition: max_step_per_read > 0.
  explicit PacedSimHardware(Simulation& sim,
                            std::chrono::nanoseconds max_step_per_read = std::chrono::milliseconds(20),
                            Clock clock = {});

  hal::TransitionStatus Init() override { return sim_.hardware().Init(); }
  /// Also starts the pacing: simulated time from here on follows the wall clock.
  hal::TransitionStatus Configure() override;
  hal::TransitionStatus Activate() override { return sim_.hardware().Activate(); }
  hal::TransitionStatus Deactivate() override { return sim_.hardware().Deactivate(); }
  /// Real-time apart from ODE's own per-thread data, allocated by the first Read on a thread.
  hal::CycleStatus Read(hal::RobotState* state) override;
  hal::CycleStatus Write(const hal::RobotCommand& command) override {
    return sim_.hardware().Write(command);
  }
  hal::Lifecycle lifecycle() const override { return sim_.hardware().lifecycle(); }
  std::string last_error() const override { return sim_.hardware().last_error(); }

  /// Simulated time dropped so far because the world could not keep up.
  std::chrono::nanoseconds dropped() const { return dropped_; }

 private:
  Simulation& sim_;
  std::chrono::nanoseconds max_step_;
  Clock clock_;
  std::chrono::nanoseconds origin_{0};  // wall-clock time at which the world's time was zero
  std::chrono::nanoseconds dropped_{0};
};

}  // namespace surefoot::sim
