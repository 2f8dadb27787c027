#include "daemon/command_validator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::daemon {
namespace {

using std::chrono::nanoseconds;

double Seconds(nanoseconds duration) { return std::chrono::duration<double>(duration).count(); }
double Seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

constexpr std::uint32_t Bit(OperatorMode mode) { return 1u << static_cast<int>(mode); }

// Modes in which each command is allowed (IsAllowed), indexed by CommandKind.
constexpr std::array<std::uint32_t, kNumCommandKinds> kAllowedIn = {
    /* damp */ Bit(OperatorMode::kDamped) | Bit(OperatorMode::kStandingUp) |
        Bit(OperatorMode::kStanding) | Bit(OperatorMode::kSittingDown),
    /* stand */ Bit(OperatorMode::kDamped) | Bit(OperatorMode::kStandingUp) |
        Bit(OperatorMode::kStanding) | Bit(OperatorMode::kSittingDown),
    /* walk */ Bit(OperatorMode::kStanding) | Bit(OperatorMode::kWalking),
    /* stop */ Bit(OperatorMode::kStanding) | Bit(OperatorMode::kWalking) |
        Bit(OperatorMode::kStopping) | Bit(OperatorMode::kReturningSafe),
    /* return-safe */ Bit(OperatorMode::kWalking) | Bit(OperatorMode::kStopping),
    /* estop */ (1u << kNumOperatorModes) - 1,
    /* reset */ Bit(OperatorMode::kFault),
};

std::string AllowedModes(CommandKind kind) {
  std::string text;
  for (int m = 0; m < kNumOperatorModes; ++m) {
    if ((kAllowedIn[static_cast<std::size_t>(kind)] & (1u << m)) == 0) continue;
    if (!text.empty()) text += ", ";
    text += ToString(static_cast<OperatorMode>(m));
  }
  return text;
}

Verdict Refuse(RefusalReason reason, std::string text) {
  Verdict verdict;
  verdict.reason = reason;
  verdict.text = std::move(text);
  return verdict;
}

// Range-checks one value; fills `verdict` and returns false on a refusal.
class RangeCheck {
 public:
  explicit RangeCheck(Verdict* verdict) : verdict_(verdict) {}

  bool Finite(const char* field, double value) {
    if (std::isfinite(value)) return true;
    std::ostringstream text;
    text << field << " = " << value << " is not a finite number";
    *verdict_ = Refuse(RefusalReason::kNotFinite, text.str());
    return false;
  }

  // lower_open: (lower, upper]; otherwise [lower, upper].
  bool Within(const char* field, double value, double lower, double upper, const char* unit,
              bool lower_open = false) {
    const bool above = lower_open ? value > lower : value >= lower;
    if (above && value <= upper) return true;
    std::ostringstream text;
    text << field << " = " << value << unit << " is out of range: " << (lower_open ? "(" : "[")
         << lower << ", " << upper << "]" << unit;
    *verdict_ = Refuse(RefusalReason::kOutOfRange, text.str());
    return false;
  }

 private:
  Verdict* verdict_;
};

void RequireInRange(const char* field, double value, double lower, double upper, bool lower_open,
                    const char* unit) {
  const bool above = lower_open ? value > lower : value >= lower;
  if (std::isfinite(value) && above && value <= upper) return;
  std::ostringstream text;
  text << field << " = " << value << unit << " is out of range: " << (lower_open ? "(" : "[")
       << lower << ", " << upper << "]" << unit;
  throw std::invalid_argument(text.str());
}

}  // namespace

std::string_view ToString(OperatorMode mode) {
  switch (mode) {
    case OperatorMode::kDamped: return "DAMPED";
    case OperatorMode::kStandingUp: return "STANDING_UP";
    case OperatorMode::kStanding: return "STANDING";
    case OperatorMode::kWalking: return "WALKING";
    case OperatorMode::kStopping: return "STOPPING";
    case OperatorMode::kReturningSafe: return "RETURNING_SAFE";
    case OperatorMode::kSittingDown: return "SITTING_DOWN";
    case OperatorMode::kFault: return "FAULT";
  }
  return "unknown";
}

std::string_view ToString(CommandKind kind) {
  switch (kind) {
    case CommandKind::kDamp: return "damp";
    case CommandKind::kStand: return "stand";
    case CommandKind::kWalk: return "walk";
    case CommandKind::kStop: return "stop";
    case CommandKind::kReturnSafe: return "return-safe";
    case CommandKind::kEStop: return "estop";
    case CommandKind::kReset: return "reset";
  }
  return "unknown";
}

std::string_view ToString(RefusalReason reason) {
  switch (reason) {
    case RefusalReason::kNone: return "none";
    case RefusalReason::kUnknownKind: return "unknown-kind";
    case RefusalReason::kStale: return "stale";
    case RefusalReason::kFuture: return "future";
    case RefusalReason::kReplayed: return "replayed";
    case RefusalReason::kTooManySessions: return "too-many-sessions";
    case RefusalReason::kNotFinite: return "not-finite";
    case RefusalReason::kOutOfRange: return "out-of-range";
    case RefusalReason::kIllegalTransition: return "illegal-transition";
    case RefusalReason::kFaultLatched: return "fault-latched";
    case RefusalReason::kUnavailable: return "unavailable";
    case RefusalReason::kRateLimited: return "rate-limited";
    case RefusalReason::kSuperseded: return "superseded";
  }
  return "unknown";
}

bool IsAllowed(CommandKind kind, OperatorMode mode) {
  return (kAllowedIn[static_cast<std::size_t>(kind)] & Bit(mode)) != 0;
}

void ValidateCommandLimits(const CommandLimits& limits) {
  RequireInRange("dds.limits.max_age", Seconds(limits.max_age), 0.0, 60.0, true, " s");
  RequireInRange("dds.limits.max_future", Seconds(limits.max_future), 0.0, 10.0, false, " s");
  RequireInRange("dds.limits.max_speed", limits.max_speed, 0.0, 2.0, true, " m/s");
  RequireInRange("dds.limits.max_yaw_rate", limits.max_yaw_rate, 0.0, 2.0, false, " rad/s");
  RequireInRange("dds.limits.max_target_distance", limits.max_target_distance, 0.0, 100.0, true,
                 " m");
  RequireInRange("dds.limits.min_speed", limits.min_speed, 0.0, limits.max_speed, false, " m/s");
  RequireInRange("dds.limits.probing_speed", limits.probing_speed, 0.0, limits.max_speed, false,
                 " m/s");
  RequireInRange("dds.limits.max_sessions", limits.max_sessions, 1, 4096, false, "");
  RequireInRange("dds.limits.max_sessions_per_writer", limits.max_sessions_per_writer, 1, 4096,
                 false, "");
}

CommandValidator::CommandValidator(const CommandLimits& limits) : limits_(limits) {
  ValidateCommandLimits(limits_);
  sessions_.reserve(static_cast<std::size_t>(limits_.max_sessions));
}

CommandValidator::Session* CommandValidator::FindOrAddSession(const CommandRequest& command,
                                                              std::int64_t now_ns,
                                                              Verdict* verdict) {
  const std::int64_t quiet_ns = (limits_.max_age + limits_.max_future).count();
  int writer_sessions = 0;
  Session* writer_oldest = nullptr;
  for (Session& session : sessions_) {
    if (session.id == command.session) {
      if (session.writer == command.writer) return &session;
      std::ostringstream text;
      text << "session " << std::hex << std::showbase << command.session << std::dec
           << " belongs to another DDS writer (a session is bound to the client that opened "
              "it)";
      *verdict = Refuse(RefusalReason::kReplayed, text.str());
      return nullptr;
    }
    if (session.writer == command.writer) {
      ++writer_sessions;
      if (writer_oldest == nullptr || session.last_seen_ns < writer_oldest->last_seen_ns) {
        writer_oldest = &session;
      }
    }
  }
  // One writer holds at most its share: it reuses its own quietest entry, or is refused. (A
  // command whose writer is unknown, 0, has no share.)
  if (command.writer != 0 &&
      writer_sessions >= std::min(limits_.max_sessions_per_writer, limits_.max_sessions)) {
    if (now_ns - writer_oldest->last_seen_ns > quiet_ns) {
      *writer_oldest = {command.session, command.writer, 0, now_ns};
      return writer_oldest;
    }
    std::ostringstream text;
    text << "session " << std::hex << std::showbase << command.session << std::dec
         << ": this DDS writer already has max_sessions_per_writer = "
         << limits_.max_sessions_per_writer << " sessions active in the last "
         << Seconds(limits_.max_age + limits_.max_future) << " s";
    *verdict = Refuse(RefusalReason::kTooManySessions, text.str());
    return nullptr;
  }
  if (sessions_.size() < static_cast<std::size_t>(limits_.max_sessions)) {
    sessions_.push_back({command.session, command.writer, 0, now_ns});
    return &sessions_.back();
  }
  // Reuse the least recently seen entry only if that session is quiet for longer than any of
  // its commands could stay fresh: a replay of them is then refused as stale.
  auto oldest = std::min_element(sessions_.begin(), sessions_.end(),
                                 [](const Session& a, const Session& b) {
                                   return a.last_seen_ns < b.last_seen_ns;
                                 });
  if (now_ns - oldest->last_seen_ns <= quiet_ns) {
    std::ostringstream text;
    text << "session " << std::hex << std::showbase << command.session << std::dec
         << ": all max_sessions = " << limits_.max_sessions << " sessions were active in the last "
         << Seconds(limits_.max_age + limits_.max_future) << " s";
    *verdict = Refuse(RefusalReason::kTooManySessions, text.str());
    return nullptr;
  }
  *oldest = {command.session, command.writer, 0, now_ns};
  return &*oldest;
}

Verdict CommandValidator::Validate(const CommandRequest& command, const RobotContext& robot) {
  // 1. Freshness.
  const std::int64_t age_ns = robot.now_ns - command.stamp_ns;
  if (age_ns > limits_.max_age.count()) {
    std::ostringstream text;
    text << "stamp_ns = " << command.stamp_ns << " is " << Seconds(age_ns)
         << " s old: more than max_age " << Seconds(limits_.max_age)
         << " s (a delayed or replayed command, or clocks out of step)";
    return Refuse(RefusalReason::kStale, text.str());
  }
  if (-age_ns > limits_.max_future.count()) {
    std::ostringstream text;
    text << "stamp_ns = " << command.stamp_ns << " is " << Seconds(-age_ns)
         << " s ahead of the daemon's clock: more than max_future " << Seconds(limits_.max_future)
         << " s (clocks out of step)";
    return Refuse(RefusalReason::kFuture, text.str());
  }

  // 2. Sequence number within the session.
  if (command.sequence_number == 0) {
    return Refuse(RefusalReason::kOutOfRange, "sequence_number = 0 is out of range: >= 1");
  }
  Verdict refusal;
  Session* session = FindOrAddSession(command, robot.now_ns, &refusal);
  if (session == nullptr) return refusal;
  if (command.sequence_number <= session->last_sequence) {
    std::ostringstream text;
    text << "sequence_number = " << command.sequence_number
         << " does not increase in session " << std::hex << std::showbase << command.session
         << std::dec << ": the last one was " << session->last_sequence
         << " (a replayed or reordered command)";
    return Refuse(RefusalReason::kReplayed, text.str());
  }
  session->last_sequence = command.sequence_number;
  session->last_seen_ns = robot.now_ns;

  // 3. Kind.
  if (command.kind < 0 || command.kind >= kNumCommandKinds) {
    std::ostringstream text;
    text << "kind = " << command.kind << " is not a command: 0 to " << kNumCommandKinds - 1
         << " (damp, stand, walk, stop, return-safe, estop, reset)";
    return Refuse(RefusalReason::kUnknownKind, text.str());
  }
  const auto kind = static_cast<CommandKind>(command.kind);

  Verdict verdict;
  ValidatedCommand validated;
  validated.kind = kind;
  validated.session = command.session;
  validated.sequence_number = command.sequence_number;

  // 4. and 5. A walk's numbers.
  if (kind == CommandKind::kWalk) {
    const WalkRequest& walk = command.walk;
    RangeCheck check(&verdict);
    if (!check.Finite("walk.direction_B[0]", walk.direction_B[0]) ||
        !check.Finite("walk.direction_B[1]", walk.direction_B[1]) ||
        !check.Finite("walk.target_W[0]", walk.target_W[0]) ||
        !check.Finite("walk.target_W[1]", walk.target_W[1]) ||
        !check.Finite("walk.speed", walk.speed) || !check.Finite("walk.yaw_rate", walk.yaw_rate)) {
      return verdict;
    }
    if (walk.goal != GoalKind::kDirection && walk.goal != GoalKind::kTarget) {
      std::ostringstream text;
      text << "walk.goal = " << static_cast<int>(walk.goal)
           << " is out of range: 0 (direction) or 1 (target)";
      return Refuse(RefusalReason::kOutOfRange, text.str());
    }
    const bool speed_ok =
        limits_.min_speed > 0.0
            ? check.Within("walk.speed", walk.speed, limits_.min_speed, limits_.max_speed, " m/s")
            : check.Within("walk.speed", walk.speed, 0.0, limits_.max_speed, " m/s", true);
    if (!speed_ok) {
      verdict.text += limits_.speed_note;
      return verdict;
    }
    if (walk.probe && limits_.probing_speed > 0.0 &&
        !(std::abs(walk.speed - limits_.probing_speed) <= 1e-9 * limits_.probing_speed)) {
      std::ostringstream text;
      text << "walk.speed = " << walk.speed << " m/s is out of range for a probing walk: ["
           << limits_.probing_speed << ", " << limits_.probing_speed << "] m/s"
           << limits_.probing_speed_note;
      return Refuse(RefusalReason::kOutOfRange, text.str());
    }
    if (
        !check.Within("walk.yaw_rate", walk.yaw_rate, -limits_.max_yaw_rate,
                      limits_.max_yaw_rate, " rad/s")) {
      return verdict;
    }
    validated.walk = walk;
    if (walk.goal == GoalKind::kDirection) {
      if (!check.Within("walk.direction_B[0]", walk.direction_B[0], -1.0, 1.0, "") ||
          !check.Within("walk.direction_B[1]", walk.direction_B[1], -1.0, 1.0, "")) {
        return verdict;
      }
      const double norm = std::hypot(walk.direction_B[0], walk.direction_B[1]);
      if (norm < 0.1) {
        std::ostringstream text;
        text << "walk.direction_B = (" << walk.direction_B[0] << ", " << walk.direction_B[1]
             << ") is out of range: its norm " << norm << " is below 0.1";
        return Refuse(RefusalReason::kOutOfRange, text.str());
      }
      validated.walk.direction_B = {walk.direction_B[0] / norm, walk.direction_B[1] / norm};
    } else {
      if (!std::isfinite(robot.p_WB[0]) || !std::isfinite(robot.p_WB[1])) {
        return Refuse(RefusalReason::kUnavailable,
                      "walk.target_W needs the base position estimate, and the daemon has none "
                      "now (it has one while the WBC stands or walks the robot)");
      }
      const double distance = std::hypot(walk.target_W[0] - robot.p_WB[0],
                                         walk.target_W[1] - robot.p_WB[1]);
      if (!(distance <= limits_.max_target_distance)) {
        std::ostringstream text;
        text << "walk.target_W = (" << walk.target_W[0] << ", " << walk.target_W[1]
             << ") m is out of range: " << distance << " m from the robot, more than "
             << limits_.max_target_distance << " m";
        return Refuse(RefusalReason::kOutOfRange, text.str());
      }
      validated.walk.direction_B = {1.0, 0.0};
    }
  }

  // 6. Capability.
  if (!limits_.locomotion && (kind == CommandKind::kWalk || kind == CommandKind::kReturnSafe)) {
    return Refuse(RefusalReason::kUnavailable,
                  "walking is not available in this build: no locomotion controller (" +
                      std::string(ToString(kind)) + " refused)");
  }
  if (!limits_.probing && kind == CommandKind::kWalk && validated.walk.probe) {
    return Refuse(RefusalReason::kUnavailable,
                  "walk.probe = true is not available in this daemon: no probing state machine "
                  "(walk without probing, the MPC-only baseline, is)");
  }
  if (!limits_.probing && kind == CommandKind::kReturnSafe) {
    return Refuse(RefusalReason::kUnavailable,
                  "return-safe is not available in this daemon: no probing state machine, so no "
                  "remembered safe footholds");
  }

  // 7. Mode.
  if (robot.mode == OperatorMode::kFault && kind != CommandKind::kEStop &&
      kind != CommandKind::kReset) {
    return Refuse(RefusalReason::kFaultLatched,
                  std::string(ToString(kind)) +
                      " is not allowed while a fault is latched (mode FAULT): estop and reset only");
  }
  if (!IsAllowed(kind, robot.mode)) {
    return Refuse(RefusalReason::kIllegalTransition,
                  std::string(ToString(kind)) + " is not allowed in mode " +
                      std::string(ToString(robot.mode)) + ": allowed in " + AllowedModes(kind));
  }

  const bool walking = robot.mode == OperatorMode::kWalking || robot.mode == OperatorMode::kStopping;
  if (kind == CommandKind::kReturnSafe && !robot.walk_probe) {
    return Refuse(RefusalReason::kIllegalTransition,
                  "return-safe is not allowed during a walk without probing: it has no safe "
                  "footholds to return to (stop it instead)");
  }
  if (kind == CommandKind::kWalk && walking && validated.walk.probe != robot.walk_probe) {
    return Refuse(RefusalReason::kIllegalTransition,
                  std::string("walk.probe = ") + (validated.walk.probe ? "true" : "false") +
                      " is not allowed during a walk " + (robot.walk_probe ? "with" : "without") +
                      " probing: stop it first (a walk may turn, not change its kind)");
  }

  verdict.accepted = true;
  verdict.text = "accepted";
  verdict.command = validated;
  return verdict;
}

}  // namespace surefoot::daemon
