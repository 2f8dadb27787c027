#pragma once
/// @file
/// What the rt loop publishes each cycle (to the other threads and to the shared-memory state
/// segment) and what the supervisor loop asks of it. Both are trivially copyable values.

#include <array>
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
  kWalking,      ///< the WBC tracking the MPC's crawl (the mpc loop's policy); see WalkState
};
std::string_view ToString(ControlMode mode);

/// What the operator (through the supervisor loop) wants of the rt loop.
/// kBalance hands a standing robot (ControlMode::kStanding) to the WBC. kWalk starts (or turns)
/// a crawl in OperatorIntent::walk_direction_B from standing, balancing or walking, probing each
/// foothold when OperatorIntent::walk_probe. kStand while walking is "stop": the stride's swing
/// in progress ends (a probing walk first puts an unverified foot back on its latest safe
/// foothold), then the WBC stands. kReturnSafe, during a probing walk: the probing foot goes back
/// to its latest safe foothold and the walk stops.
enum class Request : std::uint8_t { kNone = 0, kDamp, kStand, kSitDown, kBalance, kWalk, kReturnSafe };
std::string_view ToString(Request request);

/// The supervisor's latest word to the rt loop, published as a whole (latest wins). The rt loop
/// acts on a request once, when `sequence` changes; a request that arrives while a fault is
/// latched is dropped (after a reset the operator asks again). `resets` counts reset requests.
struct OperatorIntent {
  std::uint64_t sequence = 0;
  Request request = Request::kNone;
  std::uint64_t resets = 0;
  /// For kWalk: the direction of motion in the base heading frame (x forward, y left), unit.
  std::array<double, 2> walk_direction_B{1.0, 0.0};
  /// For kWalk: probe each foothold (needs a probing component), use the elevation map, and the
  /// base speed asked for (m/s; the crawl's pace sets what is allowed, see the validator).
  bool walk_probe = false;
  bool walk_use_map = false;
  double walk_speed = 0.0;
  /// Direct stop requests (RtScheduler::RequestStop) made before this intent's command was
  /// validated: an intent with fewer than the rt loop has taken predates a stop and is not
  /// applied (superseded). The supervisor's own sit-down on shutdown uses the maximum.
  std::uint64_t stops_seen = 0;
};

/// The rt loop's estimate of the robot, as plain numbers (the estimator's, estimation/
/// estimator.h, while the WBC runs; `valid` false otherwise). W is the odometry frame.
struct EstimateSnapshot {
  bool valid = false;
  std::array<double, 3> p_WB{};             ///< base position, m
  std::array<double, 4> quaternion_WB{1.0, 0.0, 0.0, 0.0};  ///< (w, x, y, z)
  std::array<double, 3> v_WB{};             ///< base velocity in W, m/s
  std::array<double, 3> w_WB{};             ///< base angular velocity in W, rad/s
  std::array<double, 3> p_WCm{};            ///< centre of mass, m
  std::array<std::array<double, 3>, 4> p_WF{};  ///< feet, m
  std::array<std::array<double, 3>, 4> f_WF{};  ///< estimated contact forces on the robot, N
  std::array<bool, 4> in_contact{};
  std::array<double, 3> external_force_W{};     ///< momentum observer, N
  std::array<double, 3> external_torque_W{};    ///< N m
  std::array<double, 3> surface_normal_W{0.0, 0.0, 1.0};  ///< plane through the latest contacts
  std::array<double, 3> surface_point_W{};      ///< a point of that plane, m
};

/// The probing state machine as telemetry and the state segment show it (probing::ProbingStatus
/// as plain numbers; NaN where not applicable).
struct ProbingSnapshot {
  bool active = false;                   ///< a probing walk runs
  std::array<std::uint8_t, 4> phase{};   ///< probing::LegPhase codes of FR, FL, RR, RL
  std::int8_t probing_leg = -1;
  std::uint8_t stop_reason = 0;          ///< probing::StopReason code
  std::uint64_t strides = 0;
  std::uint64_t probes = 0;
  std::uint64_t collapses = 0;
  std::array<double, 3> f_probe_W{};     ///< N, the envelope force pressed now (NaN: none)
  std::array<double, 3> envelope_min_W{};  ///< N, the current envelope's bounds
  std::array<double, 3> envelope_max_W{};
  /// N, what each foot's current foothold is trusted with (probing::ProbingStatus; +inf: a
  /// foothold the walk started on), FR, FL, RR, RL.
  std::array<double, 4> trusted_load_n{};
};

/// The crawl as the rt loop and the mpc loop share it. The rt loop sets the request fields; the
/// mpc loop reads them from the published DaemonState, and the rt loop reports which solution
/// it tracks.
struct WalkState {
  std::uint64_t request = 0;    ///< kWalk requests taken (a change: walk in `direction_B`)
  /// Walks started from standing (1 for the first). The mpc loop stamps each solution with the
  /// walk of the state it planned from; the rt loop tracks only solutions of the current walk
  /// (a solution finished after the previous walk ended must not end the next one).
  std::uint64_t walk = 0;
  std::array<double, 2> direction_B{1.0, 0.0};
  bool probe = false;           ///< the walk probes its footholds (OperatorIntent::walk_probe)
  bool use_map = false;
  double speed = 0.0;           ///< m/s asked for
  bool stopping = false;        ///< stop asked: end the swing in progress, then stand
  std::uint64_t tracked_solution = 0;  ///< MpcSolution::sequence the WBC tracks (0: none)
  std::uint64_t fallbacks = 0;  ///< walks ended because the MPC's solution was unusable or late
  bool return_safe = false;     ///< return-safe asked (probing walks)
  ProbingSnapshot probing;      ///< the mpc loop's latest, while probing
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
  /// `sequence` of the last intent taken but not applied because a direct stop superseded it.
  std::uint64_t superseded_intent = 0;
  SafetyStatus safety;
  LoopTiming timing;                    ///< the rt loop's timing (zero under lock-step)
  EstimateSnapshot estimate;
  WalkState walk;
  /// The rt loop's direct requests (RtScheduler::RequestEStop, RequestStop), as counts taken:
  /// each is acted on in the first cycle that sees it; `*_cycle` is that cycle.
  std::uint64_t estops_taken = 0;
  std::uint64_t estop_cycle = 0;
  std::uint64_t stops_taken = 0;
  std::uint64_t stop_cycle = 0;
};

}  // namespace surefoot::daemon
