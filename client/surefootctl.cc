#include "client/surefootctl.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "client/json_line.h"
#include "client/top.h"
#include "idl/dds_topics.h"

namespace surefoot::client {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::duration;
using std::chrono::duration_cast;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr const char* kLegNames[4] = {"FR", "FL", "RR", "RL"};

std::int64_t WallClockNs() {
  return duration_cast<nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

nanoseconds Seconds(double seconds) { return duration_cast<nanoseconds>(duration<double>(seconds)); }

std::uint64_t NewSession() {
  std::random_device random;
  std::uint64_t session = 0;
  while (session == 0) session = (std::uint64_t{random()} << 32) | random();
  return session;
}

std::string Origin() {
  const char* user = std::getenv("USER");
  char host[256] = "localhost";
  gethostname(host, sizeof(host) - 1);
  host[sizeof(host) - 1] = '\0';
  return std::string(user != nullptr ? user : "unknown") + "@" + host;
}

std::string Hex(std::uint64_t value) {
  std::ostringstream text;
  text << "0x" << std::hex << std::setw(16) << std::setfill('0') << value;
  return text.str();
}

std::optional<surefoot_CommandKind> KindOf(const std::string& command) {
  if (command == "damp") return surefoot_CMD_DAMP;
  if (command == "stand") return surefoot_CMD_STAND;
  if (command == "walk") return surefoot_CMD_WALK;
  if (command == "stop") return surefoot_CMD_STOP;
  if (command == "return-safe") return surefoot_CMD_RETURN_SAFE;
  if (command == "estop") return surefoot_CMD_ESTOP;
  if (command == "reset") return surefoot_CMD_RESET;
  return std::nullopt;
}

template <std::size_t N>
std::span<const double> Span(const double (&values)[N]) {
  return std::span<const double>(values, N);
}

std::string JsonTiming(const surefoot_LoopTiming& timing) {
  return JsonLine()
      .Add("period_ns", std::int64_t{timing.period_ns})
      .Add("cycles", std::uint64_t{timing.cycles})
      .Add("deadline_misses", std::uint64_t{timing.deadline_misses})
      .Add("cycle_time_p50_ns", std::int64_t{timing.cycle_time_p50_ns})
      .Add("cycle_time_p99_ns", std::int64_t{timing.cycle_time_p99_ns})
      .Add("cycle_time_max_ns", std::int64_t{timing.cycle_time_max_ns})
      .str();
}

std::string JsonTelemetry(const std::string& robot, const surefoot_Telemetry& t) {
  std::string forces = "[";
  std::string contacts = "[";
  for (int leg = 0; leg < surefoot_NUM_LEGS; ++leg) {
    if (leg > 0) {
      forces += ',';
      contacts += ',';
    }
    forces += '[';
    for (int k = 0; k < 3; ++k) {
      if (k > 0) forces += ',';
      forces += JsonLine::Number(t.f_W[leg][k]);
    }
    forces += ']';
    contacts += t.contact[leg] ? "true" : "false";
  }
  forces += ']';
  contacts += ']';
  return JsonLine()
      .Add("type", "telemetry")
      .Add("robot", robot)
      .Add("stamp_ns", std::int64_t{t.stamp_ns})
      .Add("time_ns", std::int64_t{t.time_ns})
      .Add("cycle", std::uint64_t{t.cycle})
      .Add("mode", dds::ModeName(t.mode))
      .Add("p_WB", Span(t.base.p_WB))
      .Add("quat_WB", Span(t.base.quat_WB))
      .Add("v_WB", Span(t.base.v_WB))
      .Add("w_B", Span(t.base.w_B))
      .Add("q", Span(t.joints.q))
      .Add("qd", Span(t.joints.qd))
      .Add("tau", Span(t.joints.tau))
      .AddRaw("f_W", forces)
      .AddRaw("contact", contacts)
      .Add("external_force_W", Span(t.external_force_W))
      .Add("external_torque_W", Span(t.external_torque_W))
      .AddRaw("wbc", JsonTiming(t.wbc))
      .AddRaw("mpc", JsonTiming(t.mpc))
      .Add("faults", std::uint32_t{t.faults})
      .Add("fault_text", t.fault_text)
      .Add("last_session", Hex(t.last_session))
      .Add("last_sequence", std::uint64_t{t.last_sequence})
      .Add("applied_command_id", std::uint64_t{t.applied_command_id})
      .str();
}

std::string TextTelemetryLine(const surefoot_Telemetry& t) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << "t " << static_cast<double>(t.time_ns) * 1e-9
       << " s  " << dds::ModeName(t.mode) << "  p_WB (" << t.base.p_WB[0] << ", "
       << t.base.p_WB[1] << ", " << t.base.p_WB[2] << ") m  contacts ";
  for (int leg = 0; leg < surefoot_NUM_LEGS; ++leg) line << (t.contact[leg] ? '1' : '0');
  line << "  faults " << (t.faults == 0 ? "none" : t.fault_text) << "  wbc misses "
       << t.wbc.deadline_misses;
  return line.str();
}

std::string TextStatus(const std::string& robot, const surefoot_Telemetry& t) {
  auto ms = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-6; };
  std::ostringstream text;
  text << std::fixed << std::setprecision(3);
  text << "robot " << robot << ": " << dds::ModeName(t.mode) << " (cycle " << t.cycle << ", t "
       << static_cast<double>(t.time_ns) * 1e-9 << " s)\n";
  text << "  base     p_WB (" << t.base.p_WB[0] << ", " << t.base.p_WB[1] << ", " << t.base.p_WB[2]
       << ") m, v_WB (" << t.base.v_WB[0] << ", " << t.base.v_WB[1] << ", " << t.base.v_WB[2]
       << ") m/s\n";
  text << "  feet     ";
  for (int leg = 0; leg < surefoot_NUM_LEGS; ++leg) {
    text << kLegNames[leg] << (t.contact[leg] ? " contact " : " swing   ") << std::setprecision(1)
         << t.f_W[leg][2] << " N" << (leg < 3 ? ", " : "\n") << std::setprecision(3);
  }
  text << "  faults   " << (t.faults == 0 ? "none" : t.fault_text) << "\n";
  for (const auto& [name, timing] : {std::pair{"wbc", t.wbc}, std::pair{"mpc", t.mpc}}) {
    text << "  " << name << "      period " << ms(timing.period_ns) << " ms, cycle p50/p99/max "
         << ms(timing.cycle_time_p50_ns) << "/" << ms(timing.cycle_time_p99_ns) << "/"
         << ms(timing.cycle_time_max_ns) << " ms, deadline misses " << timing.deadline_misses
         << "\n";
  }
  text << "  last command  session " << Hex(t.last_session) << " #" << t.last_sequence << "\n";
  return text.str();
}

std::string FormatEvent(const std::string& robot, const surefoot_Event& e, bool json) {
  if (json) {
    return JsonLine()
        .Add("type", "event")
        .Add("robot", robot)
        .Add("stamp_ns", std::int64_t{e.stamp_ns})
        .Add("kind", dds::EventKindName(e.kind))
        .Add("mode", dds::ModeName(e.mode))
        .Add("leg", int{e.leg})
        .Add("faults", std::uint32_t{e.faults})
        .Add("text", e.text)
        .str();
  }
  return "event " + std::string(dds::EventKindName(e.kind)) + ": " + e.text;
}

std::string FormatProbeReport(const std::string& robot, const surefoot_ProbeReport& r, bool json) {
  auto points = [](const dds_sequence_surefoot_Vector3& sequence) {
    std::string out = "[";
    for (std::uint32_t i = 0; i < sequence._length; ++i) {
      const surefoot_Vector3& p = sequence._buffer[i];
      if (i > 0) out += ',';
      out += '[';
      out += JsonLine::Number(p.x);
      out += ',';
      out += JsonLine::Number(p.y);
      out += ',';
      out += JsonLine::Number(p.z);
      out += ']';
    }
    return out + "]";
  };
  const double p_WF[3] = {r.p_WF.x, r.p_WF.y, r.p_WF.z};
  const double target_W[3] = {r.target_W.x, r.target_W.y, r.target_W.z};
  if (json) {
    return JsonLine()
        .Add("type", "probe_report")
        .Add("robot", robot)
        .Add("stamp_ns", std::int64_t{r.stamp_ns})
        .Add("stride", std::uint64_t{r.stride})
        .Add("leg", int{r.leg})
        .Add("attempt", int{r.attempt})
        .Add("point", int{r.point})
        .Add("p_WF", Span(p_WF))
        .Add("target_W", Span(target_W))
        .AddRaw("grf_envelope_W", points(r.grf_envelope_W))
        .AddRaw("applied_W", points(r.applied_W))
        .Add("result", dds::ProbeResultName(r.result))
        .Add("displacement", r.displacement)
        .AddRaw("alternatives_W", points(r.alternatives_W))
        .str();
  }
  std::ostringstream text;
  // The largest normal force of the envelope and the one the foot really pressed at its hold.
  double envelope_fz = 0.0;
  double applied_fz = 0.0;
  for (std::uint32_t i = 0; i < r.grf_envelope_W._length; ++i) {
    if (r.grf_envelope_W._buffer[i].z > envelope_fz) {
      envelope_fz = r.grf_envelope_W._buffer[i].z;
      applied_fz = i < r.applied_W._length ? r.applied_W._buffer[i].z : 0.0;
    }
  }
  text << std::fixed << std::setprecision(3) << "probe stride " << r.stride << " leg "
       << (r.leg >= 0 && r.leg < 4 ? kLegNames[r.leg] : "?") << " attempt " << r.attempt
       << (r.point == 0 ? " foothold" : " point " + std::to_string(r.point)) << " at ("
       << r.p_WF.x << ", " << r.p_WF.y << ", " << r.p_WF.z << ") m: "
       << dds::ProbeResultName(r.result) << " (moved " << std::setprecision(1)
       << r.displacement * 100.0 << " cm; pressed " << std::setprecision(0) << applied_fz
       << " N of its " << envelope_fz << " N; " << r.applied_W._length << "/"
       << r.grf_envelope_W._length << " envelope forces)";
  return text.str();
}

// The client's DDS endpoints, made as a command needs them (a monitor identity may only read).
class Link {
 public:
  explicit Link(const Options& options)
      : options_(options),
        participant_(options.domain < 0 ? DDS_DOMAIN_DEFAULT
                                        : static_cast<dds_domainid_t>(options.domain)) {}

  void OpenCommands() {
    command_topic_.emplace(participant_);
    reply_topic_.emplace(participant_);
    commands_.emplace(participant_, *command_topic_,
                      dds::CommandWriterQos(options_.robot, Seconds(options_.lease_s)));
    replies_.emplace(participant_, *reply_topic_, dds::ReplyQos(options_.robot));
  }
  void OpenTelemetry() {
    telemetry_topic_.emplace(participant_);
    telemetry_.emplace(participant_, *telemetry_topic_, dds::TelemetryQos(options_.robot));
  }
  void OpenEvents() {
    event_topic_.emplace(participant_);
    events_.emplace(participant_, *event_topic_, dds::EventQos(options_.robot));
  }
  void OpenProbeReports() {
    probe_topic_.emplace(participant_);
    probe_reports_.emplace(participant_, *probe_topic_, dds::ProbeReportQos(options_.robot));
  }

  const dds::Participant& participant() const { return participant_; }
  const dds::Writer<surefoot_Command>& commands() const { return *commands_; }
  const dds::Reader<surefoot_Reply>& replies() const { return *replies_; }
  const dds::Reader<surefoot_Telemetry>& telemetry() const { return *telemetry_; }
  const dds::Reader<surefoot_Event>& events() const { return *events_; }
  const dds::Reader<surefoot_ProbeReport>& probe_reports() const { return *probe_reports_; }

 private:
  const Options& options_;
  dds::Participant participant_;
  std::optional<dds::Topic<surefoot_Command>> command_topic_;
  std::optional<dds::Topic<surefoot_Reply>> reply_topic_;
  std::optional<dds::Topic<surefoot_Telemetry>> telemetry_topic_;
  std::optional<dds::Topic<surefoot_Event>> event_topic_;
  std::optional<dds::Topic<surefoot_ProbeReport>> probe_topic_;
  std::optional<dds::Writer<surefoot_Command>> commands_;
  std::optional<dds::Reader<surefoot_Reply>> replies_;
  std::optional<dds::Reader<surefoot_Telemetry>> telemetry_;
  std::optional<dds::Reader<surefoot_Event>> events_;
  std::optional<dds::Reader<surefoot_ProbeReport>> probe_reports_;
};

class Runner {
 public:
  Runner(const Options& options, std::ostream& out, std::ostream& err,
         const std::atomic<bool>& interrupted)
      : options_(options),
        out_(out),
        err_(err),
        interrupted_(interrupted),
        timeout_(Seconds(options.timeout_s)),
        session_(NewSession()),
        origin_(Origin()) {}

  int RunCommand(surefoot_CommandKind kind) {
    Link link(options_);
    link.OpenCommands();
    if (kind == surefoot_CMD_WALK) {
      link.OpenTelemetry();
      link.OpenEvents();
    }
    if (!WaitForDaemon(link)) return NoDaemon();
    // A walk's answer is awaited even after Ctrl-C: if it was accepted, the walk loop stops it.
    const auto reply = Send(link, kind, /*interruptible=*/kind != surefoot_CMD_WALK);
    if (!reply) return kExitTimeout;
    if (!reply->accepted) return kExitRefused;
    return kind == surefoot_CMD_WALK ? Walk(link, reply->command_id) : kExitOk;
  }

  int RunStatus() {
    Link link(options_);
    link.OpenTelemetry();
    std::optional<surefoot_Telemetry> sample;
    const auto deadline = Clock::now() + timeout_;
    while (!sample && Clock::now() < deadline && !interrupted_.load()) {
      link.telemetry().TakeEach(
          [&](const surefoot_Telemetry& t, const dds_sample_info_t&) { sample = t; });
      if (!sample) std::this_thread::sleep_for(milliseconds(5));
    }
    if (!sample) return NoTelemetry();
    out_ << (options_.json ? JsonTelemetry(options_.robot, *sample) + "\n"
                           : TextStatus(options_.robot, *sample));
    return kExitOk;
  }

  int RunWatch() {
    Link link(options_);
    link.OpenTelemetry();
    link.OpenEvents();
    link.OpenProbeReports();
    const auto start = Clock::now();
    const nanoseconds line_period = Seconds(1.0 / options_.rate_hz);
    auto last_line = start - line_period;
    auto last_telemetry = start;
    bool received = false;
    bool gap_reported = false;
    int lines = 0;
    while (!interrupted_.load() && (options_.count == 0 || lines < options_.count)) {
      PrintEvents(link);
      link.probe_reports().TakeEach([&](const surefoot_ProbeReport& r, const dds_sample_info_t&) {
        out_ << FormatProbeReport(options_.robot, r, options_.json) << std::endl;
      });
      const auto now = Clock::now();
      link.telemetry().TakeEach([&](const surefoot_Telemetry& t, const dds_sample_info_t&) {
        received = true;
        gap_reported = false;
        last_telemetry = now;
        if (now - last_line < line_period) return;
        last_line = now;
        ++lines;
        out_ << (options_.json ? JsonTelemetry(options_.robot, t) : TextTelemetryLine(t))
             << std::endl;
      });
      if (!received && now - start > timeout_) return NoTelemetry();
      if (received && !gap_reported && now - last_telemetry > timeout_) {
        err_ << "surefootctl: no telemetry from robot '" << options_.robot << "' for "
             << options_.timeout_s << " s" << std::endl;
        gap_reported = true;
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
    return kExitOk;
  }

 private:
  // Waits until the daemon's own command reader matched: the reader of a participant whose
  // reply writer our reply reader matched (any other reader of the topic, a logger say, is not
  // the daemon, and a command written before the daemon's reader matched is lost).
  bool WaitForDaemon(const Link& link) {
    const auto deadline = Clock::now() + timeout_;
    while (!interrupted_.load()) {
      const auto writers = dds::MatchedWriterParticipants(link.replies().handle());
      const auto readers = dds::MatchedReaderParticipants(link.commands().handle());
      for (const dds::ParticipantKey& key : writers) {
        if (std::find(readers.begin(), readers.end(), key) != readers.end()) return true;
      }
      if (Clock::now() >= deadline) return false;
      std::this_thread::sleep_for(milliseconds(2));
    }
    return false;
  }

  int NoDaemon() {
    const std::string text = "no surefootd for robot '" + options_.robot + "' answered within " +
                             Format(options_.timeout_s) +
                             " s (is it running, with the same robot name, DDS domain and "
                             "CYCLONEDDS_URI?)";
    Problem("timeout", text);
    return kExitTimeout;
  }

  int NoTelemetry() {
    Problem("timeout", "no telemetry from surefootd for robot '" + options_.robot + "' within " +
                           Format(options_.timeout_s) + " s (is it running?)");
    return kExitTimeout;
  }

  void Problem(const std::string& error, const std::string& text) {
    if (options_.json) {
      out_ << JsonLine()
                  .Add("robot", options_.robot)
                  .Add("command", options_.command)
                  .Add("error", error)
                  .Add("text", text)
                  .str()
           << std::endl;
    }
    err_ << "surefootctl: " << text << std::endl;
  }

  static std::string Format(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
  }

  surefoot_Command Make(surefoot_CommandKind kind) {
    surefoot_Command command{};
    command.session = session_;
    command.sequence_number = ++sequence_;
    command.stamp_ns = WallClockNs();
    command.kind = kind;
    command.walk.probe = options_.probe;
    command.walk.use_map = options_.use_map;
    command.walk.goal = options_.has_target ? surefoot_GOAL_TARGET : surefoot_GOAL_DIRECTION;
    command.walk.direction_B[0] = options_.direction[0];
    command.walk.direction_B[1] = options_.direction[1];
    command.walk.target_W[0] = options_.target[0];
    command.walk.target_W[1] = options_.target[1];
    command.walk.speed = options_.speed;
    command.walk.yaw_rate = options_.yaw_rate;
    dds::CopyText(origin_, command.origin);
    return command;
  }

  // Sends a command and prints the reply; nullopt (after printing why) if none came in time.
  // `interruptible`: Ctrl-C ends the wait (not for a walk, nor for the stop that ends one).
  std::optional<surefoot_Reply> Send(const Link& link, surefoot_CommandKind kind,
                                     bool interruptible) {
    const surefoot_Command command = Make(kind);
    const std::string name(dds::CommandKindName(kind));
    const dds_return_t written = link.commands().Write(command);
    if (written != DDS_RETCODE_OK) {
      Problem("dds", name + ": the command could not be written: " + dds_strretcode(written));
      return std::nullopt;
    }
    const auto deadline = Clock::now() + timeout_;
    std::optional<surefoot_Reply> reply;
    while (!reply && Clock::now() < deadline && !(interruptible && interrupted_.load())) {
      link.replies().TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) {
        if (r.session == command.session && r.sequence_number == command.sequence_number) reply = r;
      });
      if (!reply) std::this_thread::sleep_for(milliseconds(1));
    }
    if (!reply) {
      Problem("timeout", (interruptible && interrupted_.load()
                              ? "interrupted before surefootd for robot '" + options_.robot +
                                    "' answered " + name + " #" +
                                    std::to_string(command.sequence_number)
                              : "surefootd for robot '" + options_.robot + "' did not answer " +
                                    name + " #" + std::to_string(command.sequence_number) +
                                    " within " + Format(options_.timeout_s) + " s"));
      return std::nullopt;
    }
    if (options_.json) {
      out_ << JsonLine()
                  .Add("type", "reply")
                  .Add("robot", options_.robot)
                  .Add("command", name)
                  .Add("session", Hex(reply->session))
                  .Add("sequence", std::uint64_t{reply->sequence_number})
                  .Add("accepted", reply->accepted)
                  .Add("reason", dds::ReasonName(reply->reason))
                  .Add("text", reply->text)
                  .Add("mode", dds::ModeName(reply->mode))
                  .Add("command_id", std::uint64_t{reply->command_id})
                  .str()
           << std::endl;
    } else if (reply->accepted) {
      out_ << name << ": " << reply->text << " (mode now " << dds::ModeName(reply->mode) << ")"
           << std::endl;
    } else {
      out_ << name << ": refused (" << dds::ReasonName(reply->reason) << "): " << reply->text
           << std::endl;
    }
    return reply;
  }

  void PrintEvents(const Link& link) {
    link.events().TakeEach([&](const surefoot_Event& e, const dds_sample_info_t&) {
      out_ << FormatEvent(options_.robot, e, options_.json) << std::endl;
    });
  }

  // The operator's dead-man loop after the walk `walk_id` was accepted: asserts liveliness,
  // shows progress, and stops the robot on Ctrl-C or when telemetry is lost. The walk has taken
  // effect once telemetry's applied_command_id reaches walk_id; it is over when the robot no
  // longer walks, or when a later command (another operator's, or the daemon's own stop) took
  // effect.
  int Walk(const Link& link, std::uint64_t walk_id) {
    const nanoseconds assert_period = Seconds(options_.lease_s / 4.0);
    const auto start = Clock::now();
    auto last_assert = start - assert_period;
    auto last_line = start;
    auto last_telemetry = start;
    // Events written before this walk are history (the topic keeps them for late joiners).
    link.events().TakeEach([](const surefoot_Event&, const dds_sample_info_t&) {});
    while (true) {
      const auto now = Clock::now();
      if (now - last_assert >= assert_period) {
        link.participant().AssertLiveliness();
        last_assert = now;
      }
      if (interrupted_.load()) return StopWalk(link, "interrupted: stopping");
      PrintEvents(link);
      std::optional<surefoot_Telemetry> latest;
      link.telemetry().TakeEach([&](const surefoot_Telemetry& t, const dds_sample_info_t&) {
        last_telemetry = now;
        latest = t;
        if (now - last_line >= std::chrono::seconds(1)) {
          last_line = now;
          out_ << (options_.json ? JsonTelemetry(options_.robot, t) : TextTelemetryLine(t))
               << std::endl;
        }
      });
      if (latest) {
        const surefoot_Mode mode = latest->mode;
        const std::string mode_name(dds::ModeName(mode));
        const bool walking = mode == surefoot_MODE_WALKING || mode == surefoot_MODE_STOPPING ||
                             mode == surefoot_MODE_RETURNING_SAFE;
        if (latest->applied_command_id > walk_id) {
          Problem("walk-ended", "the walk ended without this client: a later command took "
                                "effect (mode " + mode_name + ")");
          return kExitWalkEnded;
        }
        if (latest->applied_command_id == walk_id && !walking) {
          if (options_.has_target && mode == surefoot_MODE_STANDING) {
            Note("walk ended: standing at the target");
            return kExitOk;
          }
          Problem("walk-ended", "the walk ended without this client: mode " + mode_name);
          return kExitWalkEnded;
        }
        if (latest->applied_command_id < walk_id && now - start > timeout_) {
          Problem("walk-ended", "the walk did not take effect within " +
                                    Format(options_.timeout_s) + " s: mode " + mode_name);
          return kExitWalkEnded;
        }
      }
      if (now - last_telemetry > timeout_) {
        // Blind to the robot: do not keep it walking.
        StopWalk(link, "no telemetry for " + Format(options_.timeout_s) + " s: stopping");
        return kExitTimeout;
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
  }

  int StopWalk(const Link& link, const std::string& why) {
    Note(why);
    const auto reply = Send(link, surefoot_CMD_STOP, /*interruptible=*/false);
    if (!reply) return kExitTimeout;
    return reply->accepted ? kExitOk : kExitRefused;
  }

  void Note(const std::string& text) {
    if (options_.json) {
      out_ << JsonLine().Add("type", "note").Add("robot", options_.robot).Add("text", text).str()
           << std::endl;
    } else {
      err_ << "surefootctl: " << text << std::endl;
    }
  }

  const Options& options_;
  std::ostream& out_;
  std::ostream& err_;
  const std::atomic<bool>& interrupted_;
  nanoseconds timeout_;
  std::uint64_t session_;
  std::uint64_t sequence_ = 0;
  std::string origin_;
};

}  // namespace

int Run(const Options& options, std::ostream& out, std::ostream& err,
        const std::atomic<bool>& interrupted) {
  if (options.command == "top") return RunTop(options, out, err, interrupted);
  try {
    dds::ValidateRobotName(options.robot);
  } catch (const std::invalid_argument& error) {
    err << "surefootctl: --robot: " << error.what() << std::endl;
    return kExitUsage;
  }
  try {
    Runner runner(options, out, err, interrupted);
    if (options.command == "status") return runner.RunStatus();
    if (options.command == "watch") return runner.RunWatch();
    const auto kind = KindOf(options.command);
    if (!kind) {
      err << "surefootctl: unknown command " << options.command << std::endl;
      return kExitUsage;
    }
    return runner.RunCommand(*kind);
  } catch (const dds::DdsError& error) {
    const bool security = error.code() == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY;
    if (options.json) {
      out << JsonLine()
                 .Add("robot", options.robot)
                 .Add("command", options.command)
                 .Add("error", security ? "not-allowed-by-security" : "dds")
                 .Add("text", error.what())
                 .str()
          << std::endl;
    }
    err << "surefootctl: " << error.what()
        << (security ? " (this DDS identity's permissions do not allow it)"
                     : " (check CYCLONEDDS_URI and, with DDS Security, SUREFOOT_DDS_PKI and "
                       "SUREFOOT_DDS_IDENTITY; Cyclone's own message is above)")
        << std::endl;
    return kExitDdsError;
  }
}

}  // namespace surefoot::client
