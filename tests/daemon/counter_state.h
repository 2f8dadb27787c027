#pragma once
// A DaemonState whose every field is derived from one counter, and the check that a copy of it
// is whole: a torn read (fields from two writes) fails the check.

#include <chrono>
#include <cstdint>

#include "daemon/daemon_state.h"

namespace surefoot::daemon::testing {

inline DaemonState CounterState(std::uint64_t counter) {
  const auto value = static_cast<double>(counter);
  const auto ns = std::chrono::nanoseconds(static_cast<std::int64_t>(counter));
  const auto bits = static_cast<std::uint32_t>(counter);
  DaemonState state;
  state.cycle = counter;
  state.time = ns;
  state.measured.stamp = ns;
  for (auto& joint : state.measured.joints) joint = {value, value, value, value, bits};
  state.measured.imu.quaternion_WB = {value, value, value, value};
  state.measured.imu.gyro_B = {value, value, value};
  state.measured.imu.accel_B = {value, value, value};
  state.command.stamp = ns;
  for (auto& joint : state.command.joints) {
    joint = {hal::CommandMode::kPd, value, value, value, value, value};
  }
  state.applied_intent = counter;
  state.safety.faults = bits;
  state.safety.clamped_joints = bits;
  state.timing.cycles = counter;
  state.timing.deadline_misses = counter;
  state.timing.period_error.max = ns;
  state.timing.cycle_time.max = ns;
  return state;
}

/// True if every field of `state` agrees with its `cycle`.
inline bool IsWhole(const DaemonState& state) {
  const std::uint64_t c = state.cycle;
  const auto value = static_cast<double>(c);
  const auto ns = std::chrono::nanoseconds(static_cast<std::int64_t>(c));
  const auto bits = static_cast<std::uint32_t>(c);
  bool whole = state.time == ns && state.measured.stamp == ns && state.command.stamp == ns &&
               state.applied_intent == c && state.safety.faults == bits &&
               state.safety.clamped_joints == bits && state.timing.cycles == c &&
               state.timing.deadline_misses == c && state.timing.period_error.max == ns &&
               state.timing.cycle_time.max == ns;
  for (const auto& joint : state.measured.joints) {
    whole = whole && joint.position == value && joint.velocity == value &&
            joint.torque == value && joint.temperature == value && joint.faults == bits;
  }
  for (double q : state.measured.imu.quaternion_WB) whole = whole && q == value;
  for (double g : state.measured.imu.gyro_B) whole = whole && g == value;
  for (double a : state.measured.imu.accel_B) whole = whole && a == value;
  for (const auto& joint : state.command.joints) {
    whole = whole && joint.position == value && joint.velocity == value && joint.kp == value &&
            joint.kd == value && joint.torque == value;
  }
  return whole;
}

}  // namespace surefoot::daemon::testing
