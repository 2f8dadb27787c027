#pragma once
/// @file
/// The validation of operator commands at the DDS boundary (library surefoot::command_validator):
/// pure C++, no DDS, no threads, no clock of its own. The bridge decodes each surefoot.idl
/// Command into a CommandRequest, asks the validator, answers with the Verdict and hands only an
/// accepted, normalised ValidatedCommand on to the supervisor.
///
/// Checks, in this order (the first failure is the verdict):
///  1. the stamp: not older than limits.max_age, not ahead of the daemon's clock by more than
///     limits.max_future;
///  2. the sequence number: >= 1 and above the last one seen in its session (a session is one
///     client's run, bound to the DDS writer that opened it; each writer may hold at most
///     limits.max_sessions_per_writer of the table's sessions); from here on the number is used
///     up, whatever the verdict;
///  3. the kind is a CommandKind;
///  4. every number of a walk is finite;
///  5. ranges (direction, speed in [limits.min_speed, limits.max_speed], yaw rate, target
///     distance; a target needs a position estimate);
///  6. what the daemon can do: without a locomotion controller (limits.locomotion false) walk
///     and return-safe are refused as kUnavailable; without the probing state machine
///     (limits.probing false) a probing walk and return-safe are;
///  7. the mode state machine: a fault latched allows only e-stop and reset; otherwise
///     IsAllowed(kind, mode).
/// The enums mirror surefoot.idl's (same values), so the bridge converts by value.
///
/// E-stops do not depend on the validator: the bridge acts on every e-stop as it arrives,
/// before any check (daemon/dds_bridge.h), since damping is always the safe answer.

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/spsc_queue.h"

namespace surefoot::daemon {

/// The robot's mode as operators see it (surefoot.idl Mode).
enum class OperatorMode : std::uint8_t {
  kDamped = 0,
  kStandingUp,
  kStanding,
  kWalking,
  kStopping,
  kReturningSafe,
  kSittingDown,
  kFault,
};
inline constexpr int kNumOperatorModes = 8;
/// "DAMPED", "STANDING_UP", ... (the IDL's names without MODE_).
std::string_view ToString(OperatorMode mode);

/// surefoot.idl CommandKind.
enum class CommandKind : std::uint8_t {
  kDamp = 0,
  kStand,
  kWalk,
  kStop,
  kReturnSafe,
  kEStop,
  kReset,
};
inline constexpr int kNumCommandKinds = 7;
/// "damp", "stand", "walk", "stop", "return-safe", "estop", "reset" (surefootctl's words).
std::string_view ToString(CommandKind kind);

/// surefoot.idl RefusalReason.
enum class RefusalReason : std::uint8_t {
  kNone = 0,
  kUnknownKind,
  kStale,
  kFuture,
  kReplayed,
  kTooManySessions,
  kNotFinite,
  kOutOfRange,
  kIllegalTransition,
  kFaultLatched,
  kUnavailable,
  kRateLimited,  ///< the sender's command rate is over its limit (the e-stop is never limited)
  kSuperseded,   ///< accepted, then superseded before it took effect (by a stop or an e-stop)
};
/// "none", "unknown-kind", "stale", ... (surefootctl's --json words).
std::string_view ToString(RefusalReason reason);

enum class GoalKind : std::uint8_t { kDirection = 0, kTarget };

/// What a walk asks for: a value. B is the base frame (x forward, y left), W the odometry frame.
struct WalkRequest {
  bool probe = true;    ///< probe each foothold (false: the MPC-only baseline)
  bool use_map = true;  ///< footholds from the elevation map (false: blind)
  GoalKind goal = GoalKind::kDirection;
  std::array<double, 2> direction_B{1.0, 0.0};  ///< each in [-1, 1], norm >= 0.1
  std::array<double, 2> target_W{0.0, 0.0};     ///< m; within limits.max_target_distance of p_WB
  double speed = 0.025;     ///< m/s, in (0, limits.max_speed]
  double yaw_rate = 0.0;    ///< rad/s, in [-limits.max_yaw_rate, limits.max_yaw_rate]
};

/// One command as it arrived: a value. `kind` is the raw wire value, so that an unknown one can
/// be refused with its number.
struct CommandRequest {
  std::uint64_t session = 0;
  std::uint64_t sequence_number = 0;
  std::int64_t stamp_ns = 0;  ///< sender's wall clock, ns since the Unix epoch
  std::int64_t writer = 0;    ///< the DDS writer it came from (its instance handle); 0: unknown
  int kind = 0;
  WalkRequest walk;           ///< read only for a walk
};

/// An accepted command as the supervisor receives it through the wait-free hand-off: a
/// trivially copyable value.
struct ValidatedCommand {
  std::uint64_t id = 0;  ///< set by the bridge: validated commands so far (0: none yet)
  CommandKind kind = CommandKind::kStop;
  WalkRequest walk;      ///< a walk's request with direction_B of unit length; default otherwise
  std::uint64_t session = 0;          ///< of the operator's command; 0 for the bridge's own
  std::uint64_t sequence_number = 0;
  bool internal = false;  ///< issued by the bridge itself (the walking operator was lost)
  /// Direct stops the bridge had requested when it validated the command (OperatorIntent::
  /// stops_seen): a later stop supersedes it.
  std::uint64_t stops_seen = 0;
};

/// The hand-off of validated commands from the bridge to the supervisor, in order.
using CommandQueue = SpscQueue<ValidatedCommand, 32>;

/// The validator's limits: a value.
struct CommandLimits {
  std::chrono::nanoseconds max_age = std::chrono::milliseconds(500);    ///< (0, 60 s]
  std::chrono::nanoseconds max_future = std::chrono::milliseconds(100); ///< [0, 10 s]
  double max_speed = 0.1;             ///< m/s, (0, 2]
  double min_speed = 0.0;             ///< m/s, [0, max_speed]: a walk's speed is in
                                      ///< (0, max] when 0, else in [min, max]
  std::string speed_note;             ///< why the speed range is what it is (for the refusal)
  double max_yaw_rate = 0.3;          ///< rad/s, [0, 2]
  double max_target_distance = 10.0;  ///< m, (0, 100]
  int max_sessions = 256;             ///< sessions remembered at once, [1, 4096]
  int max_sessions_per_writer = 4;    ///< of them, opened by one DDS writer, [1, 4096]
  /// Whether the daemon has a locomotion controller to walk with (false: walk and return-safe
  /// are refused as kUnavailable, after their numbers are checked).
  bool locomotion = true;
  /// Whether the probing state machine runs (false: a walk with probe = true and return-safe,
  /// which walks back over the footholds probing found safe, are refused as kUnavailable).
  bool probing = true;
  /// m/s: a probing walk's speed must be this, within 1e-9 relative (the probing walk moves one
  /// probed foothold at a time and cannot walk at a chosen speed; surefootctl sends the crawl's
  /// pace by default); 0: any speed the range allows. [0, max_speed]
  double probing_speed = 0.0;
  std::string probing_speed_note;  ///< why (for the refusal)
};

/// Throws std::invalid_argument naming the field ("dds.limits.max_age"), the value and the
/// allowed range.
void ValidateCommandLimits(const CommandLimits& limits);

/// What the validator needs of the robot for one command: a value.
struct RobotContext {
  std::int64_t now_ns = 0;  ///< the daemon's wall clock (CLOCK_REALTIME), ns since the epoch
  OperatorMode mode = OperatorMode::kDamped;
  std::array<double, 2> p_WB{0.0, 0.0};  ///< m, base (x, y) in W, for target distances
  /// While walking: whether the walk probes its footholds (return-safe needs one that does; a
  /// walk of the other kind cannot take over from it).
  bool walk_probe = false;
};

/// The answer to one command: a value.
struct Verdict {
  bool accepted = false;
  RefusalReason reason = RefusalReason::kNone;
  /// For people: for a refusal the field, its value and the allowed range (or modes).
  std::string text;
  ValidatedCommand command;  ///< the normalised command (id 0), when accepted
};

/// The mode state machine: whether `kind` may be commanded in `mode`.
///   estop: always;  reset: FAULT;  damp, stand: DAMPED, STANDING_UP, STANDING, SITTING_DOWN;
///   walk: STANDING, WALKING;  stop: STANDING, WALKING, STOPPING, RETURNING_SAFE;
///   return-safe: WALKING, STOPPING (of a probing walk: the leg it sends back needs one).
/// Commands that are already in effect (stand while standing) are allowed and change nothing.
bool IsAllowed(CommandKind kind, OperatorMode mode);

/// Validates commands and remembers the last sequence number of each recent session: a value
/// (copyable). Not thread-safe; the bridge thread owns it.
class CommandValidator {
 public:
  /// Throws std::invalid_argument as ValidateCommandLimits.
  explicit CommandValidator(const CommandLimits& limits = {});

  /// The verdict on `command` (see the file comment for the checks and their order).
  Verdict Validate(const CommandRequest& command, const RobotContext& robot);

  const CommandLimits& limits() const { return limits_; }

 private:
  struct Session {
    std::uint64_t id;
    std::int64_t writer;
    std::uint64_t last_sequence;
    std::int64_t last_seen_ns;
  };
  // Finds or makes the session's entry; null (with the refusal in *verdict) when the table or
  // the writer's share of it is full of recent sessions, or another writer holds the session.
  Session* FindOrAddSession(const CommandRequest& command, std::int64_t now_ns, Verdict* verdict);

  CommandLimits limits_;
  std::vector<Session> sessions_;
};

}  // namespace surefoot::daemon
