#include "sim/paced_sim_hardware.h"

#include <ode/ode.h>
#include <time.h>

#include <cstdlib>
#include <utility>

namespace surefoot::sim {
namespace {

std::chrono::nanoseconds MonotonicNow() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds(now.tv_sec) + std::chrono::nanoseconds(now.tv_nsec);
}

}  // namespace

PacedSimHardware::PacedSimHardware(Simulation& sim, std::chrono::nanoseconds max_step_per_read,
                                   Clock clock)
    : sim_(sim), max_step_(max_step_per_read), clock_(std::move(clock)) {
  if (max_step_.count() <= 0) std::abort();  // a programmer error
  if (!clock_) clock_ = MonotonicNow;
}

hal::TransitionStatus PacedSimHardware::Configure() {
  const hal::TransitionStatus status = sim_.hardware().Configure();
  if (status == hal::TransitionStatus::kOk) origin_ = clock_() - sim_.world().time();
  return status;
}

hal::CycleStatus PacedSimHardware::Read(hal::RobotState* state) {
  // ODE's collision code needs its data on every thread that steps a world (the rt thread is not
  // the one that built it).
  thread_local const bool ode_thread_ready = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  if (!ode_thread_ready) std::abort();
  if (sim_.hardware().lifecycle() != hal::Lifecycle::kUnconfigured) {
    std::chrono::nanoseconds target = clock_() - origin_;
    const std::chrono::nanoseconds behind = target - sim_.world().time();
    if (behind > max_step_) {
      origin_ += behind - max_step_;
      dropped_ += behind - max_step_;
      target = sim_.world().time() + max_step_;
    }
    sim_.AdvanceTo(target);
  }
  return sim_.hardware().Read(state);
}

}  // namespace surefoot::sim
