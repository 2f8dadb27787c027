#pragma once
// An operator over DDS for the tests: its own participant (in a domain of its own, so traffic
// goes over loopback), a command writer with a liveliness lease, and readers of replies,
// telemetry, events and probe reports.

#include <unistd.h>

#include <chrono>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "idl/dds_topics.h"

namespace surefoot::dds::testing {

class TestOperator {
 public:
  TestOperator(dds_domainid_t domain, const std::string& robot,
               std::chrono::nanoseconds lease = kDefaultOperatorLease)
      : participant(domain),
        command_topic(participant),
        reply_topic(participant),
        telemetry_topic(participant),
        event_topic(participant),
        probe_topic(participant),
        map_topic(participant),
        commands(participant, command_topic, CommandWriterQos(robot, lease)),
        replies(participant, reply_topic, ReplyQos(robot)),
        telemetry(participant, telemetry_topic, TelemetryQos(robot)),
        events(participant, event_topic, EventQos(robot)),
        probe_reports(participant, probe_topic, ProbeReportQos(robot)),
        maps(participant, map_topic, ElevationMapQos(robot)),
        session(std::random_device{}() | (std::uint64_t{std::random_device{}()} << 32) | 1) {}

  /// Waits until the daemon's command reader and reply writer are matched.
  bool Connect(std::chrono::nanoseconds timeout = std::chrono::seconds(5)) const {
    return commands.WaitForReaders(1, timeout) && replies.WaitForWriters(1, timeout) &&
           telemetry.WaitForWriters(1, timeout) && events.WaitForWriters(1, timeout);
  }

  /// A command of this session with the next sequence number, stamped now.
  surefoot_Command Make(surefoot_CommandKind kind) {
    surefoot_Command command{};
    command.session = session;
    command.sequence_number = ++sequence;
    command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
    command.kind = kind;
    command.walk.probe = true;
    command.walk.use_map = true;
    command.walk.goal = surefoot_GOAL_DIRECTION;
    command.walk.direction_B[0] = 1.0;
    command.walk.speed = 0.025;
    CopyText("test@localhost", command.origin);
    return command;
  }

  /// Writes `command` and waits for the reply to it.
  std::optional<surefoot_Reply> Send(const surefoot_Command& command,
                                     std::chrono::nanoseconds timeout = std::chrono::seconds(5)) {
    if (commands.Write(command) != DDS_RETCODE_OK) return std::nullopt;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<surefoot_Reply> answer;
    while (!answer && std::chrono::steady_clock::now() < deadline) {
      replies.TakeEach([&](const surefoot_Reply& reply, const dds_sample_info_t&) {
        if (reply.session == command.session &&
            reply.sequence_number == command.sequence_number) {
          answer = reply;
        }
      });
      if (!answer) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return answer;
  }

  std::optional<surefoot_Reply> Send(surefoot_CommandKind kind) { return Send(Make(kind)); }

  /// Telemetry samples until `done(sample)` or the timeout; returns the last one seen.
  template <typename Done>
  std::optional<surefoot_Telemetry> WaitForTelemetry(Done done,
                                                     std::chrono::nanoseconds timeout = std::chrono::seconds(5)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<surefoot_Telemetry> last;
    bool finished = false;
    while (!finished && std::chrono::steady_clock::now() < deadline) {
      telemetry.TakeEach([&](const surefoot_Telemetry& t, const dds_sample_info_t&) {
        last = t;
        finished = finished || done(t);
      });
      if (!finished) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return finished ? last : std::nullopt;
  }

  /// Events until one of `kind` arrives or the timeout.
  std::optional<surefoot_Event> WaitForEvent(surefoot_EventKind kind,
                                             std::chrono::nanoseconds timeout = std::chrono::seconds(5)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<surefoot_Event> found;
    while (!found && std::chrono::steady_clock::now() < deadline) {
      events.TakeEach([&](const surefoot_Event& e, const dds_sample_info_t&) {
        if (!found && e.kind == kind) found = e;
      });
      if (!found) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return found;
  }

  Participant participant;
  Topic<surefoot_Command> command_topic;
  Topic<surefoot_Reply> reply_topic;
  Topic<surefoot_Telemetry> telemetry_topic;
  Topic<surefoot_Event> event_topic;
  Topic<surefoot_ProbeReport> probe_topic;
  Topic<surefoot_ElevationMap> map_topic;
  Writer<surefoot_Command> commands;
  Reader<surefoot_Reply> replies;
  Reader<surefoot_Telemetry> telemetry;
  Reader<surefoot_Event> events;
  Reader<surefoot_ProbeReport> probe_reports;
  Writer<surefoot_ElevationMap> maps;
  std::uint64_t session;
  std::uint64_t sequence = 0;
};

}  // namespace surefoot::dds::testing
