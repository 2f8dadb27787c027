#pragma once
/// @file
/// What the rt loop publishes each cycle (to the other threads and to the shared-memory state
/// segment) and what the supervisor loop asks of it. Both are trivially copyable values.

#include <chrono>
#include <cstdint>
#include <string_view>

#include "daemon/loop_stats.h"
#include "daemon/safety_supervisor.h"
#include "hal/hardware.h"

namespace surefoot::daemon {

/// What the rt loop's controller is doing.
enum class ControlMode : std::uint8_t {
  kDamping = 0,  ///< damping command: after activation, after a sit-down, on request or on fault
  kStandingUp,   ///< joint PD from the measured pose to the nominal stance
  kStanding,     ///< holding the nominal stance
  kSittingDown,  ///< joint PD from the measured pose to the sit pose, then damping
  kBalancing,    ///< the WBC (estimation + balance modes + whole-body control), from standing
};
std::string_view ToString(ControlMode mode);

/// What the operator (through the supervisor loop) wants of the rt loop.
/// kBalance hands a standing robot (ControlMode::kStanding) to the WBC.
enum class Request : std::uint8_t { kNone = 0, kDamp, kStand, kSitDown, kBalance };
std::string_view ToString(Request request);

/// The supervisor's latest word to the rt loop, published as a whole (latest wins). The rt loop
/// acts on a request once, when `sequence` changes; a request that arrives while a fault is
/// latched is dropped (after a reset the operator asks again). `resets` counts reset requests.
struct OperatorIntent {
  std::uint64_t sequence = 0;
  Request request = Request::kNone;
  std::uint64_t resets = 0;
};

/// The full state of one rt cycle.
struct DaemonState {
  std::uint64_t cycle = 0;              ///< cycles since the loop started (1 after the first)
  std::chrono::nanoseconds time{0};     ///< the cycle's time: CLOCK_MONOTONIC, or simulated time
  hal::RobotState measured;             ///< as hal Read delivered it
  hal::CycleStatus read_status = hal::CycleStatus::kOk;
  hal::CycleStatus write_status = hal::CycleStatus::kOk;
  hal::RobotCommand command;            ///< as written to hal (after the safety supervisor)
  ControlMode mode = ControlMode::kDamping;
  std::uint64_t applied_intent = 0;     ///< `sequence` of the last OperatorIntent taken
  SafetyStatus safety;
  LoopTiming timing;                    ///< the rt loop's timing (zero under lock-step)
};

}  // namespace surefoot::daemon
