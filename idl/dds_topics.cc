#include "idl/dds_topics.h"

#include <array>
#include <stdexcept>

namespace surefoot::dds {
namespace {

bool IsNameCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

template <std::size_t N>
std::string_view NameOf(const std::array<std::string_view, N>& names, int value) {
  return value >= 0 && static_cast<std::size_t>(value) < N ? names[static_cast<std::size_t>(value)]
                                                            : std::string_view("unknown");
}

}  // namespace

void ValidateRobotName(const std::string& robot) {
  const char* rule = "(letters, digits, '_' and '-'; 1 to 63 characters)";
  if (robot.empty() || robot.size() > static_cast<std::size_t>(kMaxRobotNameLength)) {
    throw std::invalid_argument("robot name '" + robot + "' has " + std::to_string(robot.size()) +
                                " characters " + rule);
  }
  for (const char c : robot) {
    if (!IsNameCharacter(c)) {
      throw std::invalid_argument("robot name '" + robot + "': character '" + std::string(1, c) +
                                  "' is not allowed " + rule);
    }
  }
}

Qos CommandWriterQos(const std::string& robot, std::chrono::nanoseconds lease) {
  return Qos()
      .Reliable()
      .KeepLast(kCommandHistory)
      .Volatile()
      .WithLiveliness(Liveliness::kManualByParticipant, lease)
      .Partition(robot);
}

Qos CommandReaderQos(const std::string& robot, std::chrono::nanoseconds max_lease) {
  return Qos()
      .Reliable()
      .KeepLast(kCommandHistory)
      .Volatile()
      .WithLiveliness(Liveliness::kManualByParticipant, max_lease)
      .Partition(robot);
}

Qos ReplyQos(const std::string& robot) {
  return Qos().Reliable().KeepLast(kReplyHistory).TransientLocal().Partition(robot);
}

Qos TelemetryQos(const std::string& robot) {
  return Qos().BestEffort().KeepLast(1).Volatile().Partition(robot);
}

Qos ProbeReportQos(const std::string& robot) {
  return Qos().Reliable().KeepLast(kProbeReportHistory).TransientLocal(kProbeReportHistory)
      .Partition(robot);
}

Qos EventQos(const std::string& robot) {
  return Qos().Reliable().KeepLast(kEventHistory).TransientLocal(kEventHistory).Partition(robot);
}

Qos ElevationMapQos(const std::string& robot) {
  return Qos().Reliable().KeepLast(1).Volatile().Partition(robot);
}

std::string_view ModeName(surefoot_Mode mode) {
  static constexpr std::array<std::string_view, 8> kNames = {
      "DAMPED",        "STANDING_UP",     "STANDING",     "WALKING",
      "STOPPING",      "RETURNING_SAFE",  "SITTING_DOWN", "FAULT"};
  return NameOf(kNames, static_cast<int>(mode));
}

std::string_view CommandKindName(surefoot_CommandKind kind) {
  static constexpr std::array<std::string_view, 7> kNames = {
      "damp", "stand", "walk", "stop", "return-safe", "estop", "reset"};
  return NameOf(kNames, static_cast<int>(kind));
}

std::string_view ReasonName(surefoot_RefusalReason reason) {
  static constexpr std::array<std::string_view, 13> kNames = {
      "none",       "unknown-kind", "stale",        "future",             "replayed",
      "too-many-sessions", "not-finite", "out-of-range", "illegal-transition", "fault-latched",
      "unavailable", "rate-limited", "superseded"};
  return NameOf(kNames, static_cast<int>(reason));
}

std::string_view EventKindName(surefoot_EventKind kind) {
  static constexpr std::array<std::string_view, 10> kNames = {
      "collapse-detected", "return-safe",     "fault-raised",  "fault-cleared",
      "operator-lost",     "mode-changed",    "probe-phase",   "stance-collapse",
      "walk-stopped",      "planning-failed"};
  return NameOf(kNames, static_cast<int>(kind));
}

std::string_view ProbeResultName(surefoot_ProbeResult result) {
  static constexpr std::array<std::string_view, 3> kNames = {"safe", "collapsed", "no-contact"};
  return NameOf(kNames, static_cast<int>(result));
}

}  // namespace surefoot::dds
