#include "daemon/dds_bridge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "idl/dds_topics.h"

namespace surefoot::daemon {
namespace {

using std::chrono::nanoseconds;
using std::chrono::steady_clock;

// The validator's enums are the IDL's, value for value.
static_assert(static_cast<int>(OperatorMode::kFault) == surefoot_MODE_FAULT);
static_assert(static_cast<int>(CommandKind::kReset) == surefoot_CMD_RESET);
static_assert(static_cast<int>(RefusalReason::kFaultLatched) == surefoot_REASON_FAULT_LATCHED);
static_assert(static_cast<int>(RefusalReason::kUnavailable) == surefoot_REASON_UNAVAILABLE);
static_assert(static_cast<int>(GoalKind::kTarget) == surefoot_GOAL_TARGET);
static_assert(static_cast<int>(ProbeOutcome::kNoContact) == surefoot_PROBE_NO_CONTACT);
static_assert(ProbeReportData::kMaxEnvelope == surefoot_MAX_ENVELOPE_POINTS);
static_assert(ProbeReportData::kMaxAlternatives == surefoot_MAX_ALTERNATIVES);
static_assert(std::is_trivially_copyable_v<ValidatedCommand>);
static_assert(std::is_trivially_copyable_v<ProbeReportData>);

constexpr const char* kLegNames[4] = {"FR", "FL", "RR", "RL"};

std::int64_t WallClockNs() {
  return std::chrono::duration_cast<nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

WalkRequest Decode(const surefoot_WalkRequest& walk) {
  WalkRequest request;
  request.probe = walk.probe;
  request.use_map = walk.use_map;
  request.goal = static_cast<GoalKind>(walk.goal);
  request.direction_B = {walk.direction_B[0], walk.direction_B[1]};
  request.target_W = {walk.target_W[0], walk.target_W[1]};
  request.speed = walk.speed;
  request.yaw_rate = walk.yaw_rate;
  return request;
}

void Encode(const WalkRequest& request, surefoot_WalkRequest* walk) {
  walk->probe = request.probe;
  walk->use_map = request.use_map;
  walk->goal = static_cast<surefoot_GoalKind>(request.goal);
  walk->direction_B[0] = request.direction_B[0];
  walk->direction_B[1] = request.direction_B[1];
  walk->target_W[0] = request.target_W[0];
  walk->target_W[1] = request.target_W[1];
  walk->speed = request.speed;
  walk->yaw_rate = request.yaw_rate;
}

void Encode(const BridgeLoopTiming& timing, surefoot_LoopTiming* out) {
  out->period_ns = timing.period.count();
  out->cycles = timing.cycles;
  out->deadline_misses = timing.deadline_misses;
  out->cycle_time_p50_ns = timing.cycle_time_p50.count();
  out->cycle_time_p99_ns = timing.cycle_time_p99.count();
  out->cycle_time_max_ns = timing.cycle_time_max.count();
}

std::string Describe(const ValidatedCommand& command) {
  std::ostringstream text;
  text << ToString(command.kind);
  if (command.kind == CommandKind::kWalk) {
    const WalkRequest& walk = command.walk;
    text << ": " << (walk.probe ? "probing" : "no probing (MPC only)") << ", "
         << (walk.use_map ? "map-aided" : "blind") << ", ";
    if (walk.goal == GoalKind::kTarget) {
      text << "to (" << walk.target_W[0] << ", " << walk.target_W[1] << ") m in W";
    } else {
      text << "direction (" << walk.direction_B[0] << ", " << walk.direction_B[1] << ") in B";
    }
    text << " at " << walk.speed << " m/s, yaw rate " << walk.yaw_rate << " rad/s";
  }
  return text.str();
}

}  // namespace

void ValidateBridgeConfig(const BridgeConfig& config) {
  dds::ValidateRobotName(config.robot);
  if (!(config.telemetry_rate_hz > 0.0 && config.telemetry_rate_hz <= 1000.0)) {
    std::ostringstream text;
    text << "dds.telemetry_rate_hz = " << config.telemetry_rate_hz
         << " Hz is out of range: (0, 1000] Hz";
    throw std::invalid_argument(text.str());
  }
  if (config.max_operator_lease <= nanoseconds(0) ||
      config.max_operator_lease > std::chrono::seconds(10)) {
    std::ostringstream text;
    text << "dds.max_operator_lease = "
         << std::chrono::duration<double>(config.max_operator_lease).count()
         << " s is out of range: (0, 10] s";
    throw std::invalid_argument(text.str());
  }
  if (config.domain < -1 || config.domain > 232) {
    throw std::invalid_argument("dds.domain = " + std::to_string(config.domain) +
                                " is out of range: -1 (the configured default) or [0, 232]");
  }
  ValidateCommandLimits(config.limits);
}

// Every DDS entity of the bridge, in creation order (so destroyed children first).
struct DdsBridge::Endpoints {
  dds::Participant participant;
  dds::Topic<surefoot_Command> command_topic{participant};
  dds::Topic<surefoot_Reply> reply_topic{participant};
  dds::Topic<surefoot_Telemetry> telemetry_topic{participant};
  dds::Topic<surefoot_ProbeReport> probe_topic{participant};
  dds::Topic<surefoot_Event> event_topic{participant};
  dds::Topic<surefoot_ElevationMap> map_topic{participant};
  dds::GuardCondition liveliness_changed{participant};
  dds::Listener command_listener;
  std::optional<dds::Reader<surefoot_Command>> commands;
  dds::Writer<surefoot_Reply> replies;
  dds::Writer<surefoot_Telemetry> telemetry;
  dds::Writer<surefoot_ProbeReport> probe_reports;
  dds::Writer<surefoot_Event> events;
  std::optional<dds::Reader<surefoot_ElevationMap>> maps;
  std::optional<dds::ReadCondition> command_data;
  std::optional<dds::ReadCondition> map_data;
  dds::WaitSet waitset{participant};

  Endpoints(const BridgeConfig& config, bool with_maps, dds::Listener::LivelinessFn on_liveliness)
      : participant(config.domain < 0 ? DDS_DOMAIN_DEFAULT
                                      : static_cast<dds_domainid_t>(config.domain)),
        replies(participant, reply_topic, dds::ReplyQos(config.robot)),
        telemetry(participant, telemetry_topic, dds::TelemetryQos(config.robot)),
        probe_reports(participant, probe_topic, dds::ProbeReportQos(config.robot)),
        events(participant, event_topic, dds::EventQos(config.robot)) {
    // The listener runs on Cyclone's threads from the reader's creation on.
    command_listener.OnLivelinessChanged(
        [this, on_liveliness = std::move(on_liveliness)](const dds_liveliness_changed_status_t& status) {
          on_liveliness(status);
          liveliness_changed.Trigger();
        });
    commands.emplace(participant, command_topic,
                     dds::CommandReaderQos(config.robot, config.max_operator_lease),
                     &command_listener);
    command_data.emplace(*commands);
    waitset.Attach(*command_data, 1);
    waitset.Attach(liveliness_changed, 2);
    if (with_maps) {
      maps.emplace(participant, map_topic, dds::ElevationMapQos(config.robot));
      map_data.emplace(*maps);
      waitset.Attach(*map_data, 3);
    }
  }

  ~Endpoints() {
    if (map_data) waitset.Detach(*map_data);
    waitset.Detach(liveliness_changed);
    waitset.Detach(*command_data);
  }
};

DdsBridge::DdsBridge(const BridgeConfig& config, BridgeHooks hooks)
    : config_(config), hooks_(std::move(hooks)), validator_(config.limits) {
  ValidateBridgeConfig(config_);
  if (!hooks_.read_snapshot || !hooks_.request_estop || hooks_.commands == nullptr) {
    throw std::invalid_argument(
        "DdsBridge: read_snapshot, request_estop and commands are required hooks");
  }
  endpoints_ = std::make_unique<Endpoints>(
      config_, hooks_.map_intake != nullptr,
      [this](const dds_liveliness_changed_status_t& status) {
        const std::lock_guard<std::mutex> lock(liveliness_mutex_);
        liveliness_changes_.push_back({static_cast<std::int64_t>(status.last_publication_handle),
                                       status.alive_count_change});
      });
}

DdsBridge::~DdsBridge() {
  Stop();
  endpoints_.reset();  // deletes the reader (and so ends listener calls) before the members go
}

void DdsBridge::Start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { Run(); });
}

void DdsBridge::Stop() {
  if (!running_.exchange(false)) return;
  endpoints_->waitset.SetTrigger(true);
  thread_.join();
  endpoints_->waitset.SetTrigger(false);
}

BridgeStats DdsBridge::stats() const {
  BridgeStats out;
  out.commands_received = stats_.commands_received.load();
  out.commands_accepted = stats_.commands_accepted.load();
  out.commands_refused = stats_.commands_refused.load();
  out.operator_losses = stats_.operator_losses.load();
  out.telemetry_published = stats_.telemetry_published.load();
  out.telemetry_late = stats_.telemetry_late.load();
  out.probe_reports_published = stats_.probe_reports_published.load();
  out.probe_reports_lost = stats_.probe_reports_lost.load();
  out.events_published = stats_.events_published.load();
  out.maps_received = stats_.maps_received.load();
  out.maps_refused = stats_.maps_refused.load();
  return out;
}

void DdsBridge::Run() {
  const auto period = std::chrono::duration_cast<nanoseconds>(
      std::chrono::duration<double>(1.0 / config_.telemetry_rate_hz));
  auto next_tick = steady_clock::now();
  std::array<dds_attach_t, 4> triggered{};
  while (running_.load(std::memory_order_acquire)) {
    endpoints_->waitset.Wait(next_tick - steady_clock::now(), triggered);
    // Liveliness changes are taken before the commands: a loss is then handled after every
    // command its writer sent before it (so a walk sent just before the loss is stopped).
    endpoints_->liveliness_changed.Take();
    const std::vector<LivelinessChange> changes = TakeLivelinessChanges();
    HandleCommands();
    HandleLiveliness(changes);
    HandleMaps();
    const auto now = steady_clock::now();
    if (now >= next_tick) {
      Tick();
      next_tick += period;
      if (next_tick <= now) {  // a whole period late: skip, do not burst
        stats_.telemetry_late.fetch_add(1);
        next_tick = now + period;
      }
    }
  }
}

std::vector<DdsBridge::LivelinessChange> DdsBridge::TakeLivelinessChanges() {
  std::vector<LivelinessChange> changes;
  const std::lock_guard<std::mutex> lock(liveliness_mutex_);
  changes.swap(liveliness_changes_);
  return changes;
}

void DdsBridge::HandleLiveliness(const std::vector<LivelinessChange>& changes) {
  for (const LivelinessChange& change : changes) {
    if (change.alive_change >= 0 || walk_owner_ == 0 || change.writer != walk_owner_) continue;
    ValidatedCommand stop;
    stop.kind = CommandKind::kStop;
    stop.internal = true;
    HandOn(stop);
    stats_.operator_losses.fetch_add(1);
    std::ostringstream text;
    text << "the walking operator (" << walk_origin_ << ", session " << std::hex << std::showbase
         << walk_session_ << ") is no longer alive: stop and stand";
    if (config_.log) std::fprintf(stderr, "surefootd: dds: %s\n", text.str().c_str());
    PublishEvent(surefoot_EVENT_OPERATOR_LOST, -1, text.str());
    walk_owner_ = 0;
  }
}

std::uint64_t DdsBridge::HandOn(ValidatedCommand command) {
  command.id = ++handed_off_;
  hooks_.commands->Write(command);
  return command.id;
}

void DdsBridge::HandleCommands() {
  bool have_snapshot = false;
  endpoints_->commands->TakeEach([&](const surefoot_Command& command,
                                     const dds_sample_info_t& info) {
    stats_.commands_received.fetch_add(1);
    if (!have_snapshot) {
      hooks_.read_snapshot(&snapshot_);
      have_snapshot = true;
    }
    CommandRequest request;
    request.session = command.session;
    request.sequence_number = command.sequence_number;
    request.stamp_ns = command.stamp_ns;
    request.kind = static_cast<int>(command.kind);
    request.walk = Decode(command.walk);
    RobotContext robot;
    robot.now_ns = WallClockNs();
    robot.mode = snapshot_.mode;
    robot.p_WB = {snapshot_.p_WB[0], snapshot_.p_WB[1]};
    const Verdict verdict = validator_.Validate(request, robot);

    std::uint64_t command_id = 0;
    if (verdict.accepted) {
      stats_.commands_accepted.fetch_add(1);
      if (verdict.command.kind == CommandKind::kEStop) hooks_.request_estop();
      command_id = HandOn(verdict.command);
      last_session_ = request.session;
      last_sequence_ = request.sequence_number;
      if (verdict.command.kind == CommandKind::kWalk) {
        walk_owner_ = static_cast<std::int64_t>(info.publication_handle);
        walk_session_ = request.session;
        walk_origin_ = command.origin;
      } else {
        walk_owner_ = 0;
      }
    } else {
      stats_.commands_refused.fetch_add(1);
    }

    surefoot_Reply reply{};
    reply.session = command.session;
    reply.sequence_number = command.sequence_number;
    reply.kind = command.kind;
    reply.accepted = verdict.accepted;
    reply.reason = static_cast<surefoot_RefusalReason>(verdict.reason);
    const std::string text =
        verdict.accepted ? "accepted: " + Describe(verdict.command) : verdict.text;
    dds::CopyText(text, reply.text);
    reply.mode = static_cast<surefoot_Mode>(snapshot_.mode);
    reply.stamp_ns = WallClockNs();
    reply.command_id = command_id;
    const dds_return_t written = endpoints_->replies.Write(reply);
    if (config_.log) {
      std::fprintf(stderr, "surefootd: dds: %s #%llu from %s (session %#llx): %s%s%s\n",
                   std::string(dds::CommandKindName(command.kind)).c_str(),
                   static_cast<unsigned long long>(command.sequence_number), command.origin,
                   static_cast<unsigned long long>(command.session),
                   verdict.accepted ? "" : "refused: ", text.c_str(),
                   written == DDS_RETCODE_OK ? "" : " (the reply could not be written)");
    }
  });
}

void DdsBridge::HandleMaps() {
  if (!endpoints_->maps) return;
  endpoints_->maps->TakeEach([&](const surefoot_ElevationMap& map, const dds_sample_info_t&) {
    stats_.maps_received.fetch_add(1);
    if (!hooks_.map_intake->Take(map)) stats_.maps_refused.fetch_add(1);
  });
}

void DdsBridge::PublishEvent(int kind, int leg, const std::string& text) {
  surefoot_Event event{};
  event.stamp_ns = WallClockNs();
  event.kind = static_cast<surefoot_EventKind>(kind);
  event.mode = static_cast<surefoot_Mode>(snapshot_.mode);
  event.leg = leg;
  event.faults = snapshot_.faults;
  dds::CopyText(text, event.text);
  if (endpoints_->events.Write(event) == DDS_RETCODE_OK) stats_.events_published.fetch_add(1);
}

void DdsBridge::Tick() {
  hooks_.read_snapshot(&snapshot_);
  const RobotSnapshot& s = snapshot_;

  // Events from what changed since the last tick.
  if (have_previous_) {
    const std::uint32_t raised = s.faults & ~previous_faults_;
    const std::uint32_t cleared = previous_faults_ & ~s.faults;
    if (raised != 0) {
      PublishEvent(surefoot_EVENT_FAULT_RAISED, -1, "fault raised; latched: " + s.fault_text);
    }
    if (cleared != 0) {
      PublishEvent(surefoot_EVENT_FAULT_CLEARED, -1,
                   s.faults == 0 ? std::string("faults cleared")
                                 : "fault cleared; still latched: " + s.fault_text);
    }
    if (s.mode != previous_mode_) {
      PublishEvent(surefoot_EVENT_MODE_CHANGED, -1,
                   "mode " + std::string(ToString(previous_mode_)) + " -> " +
                       std::string(ToString(s.mode)));
      if (s.mode == OperatorMode::kReturningSafe) {
        PublishEvent(surefoot_EVENT_RETURN_SAFE, -1, "returning over the safe footholds");
      }
    }
  }
  have_previous_ = true;
  previous_faults_ = s.faults;
  previous_mode_ = s.mode;

  surefoot_Telemetry telemetry{};
  telemetry.stamp_ns = WallClockNs();
  telemetry.time_ns = s.time.count();
  telemetry.cycle = s.cycle;
  telemetry.mode = static_cast<surefoot_Mode>(s.mode);
  Encode(s.walk, &telemetry.walk);
  for (int i = 0; i < 3; ++i) {
    telemetry.base.p_WB[i] = s.p_WB[static_cast<std::size_t>(i)];
    telemetry.base.v_WB[i] = s.v_WB[static_cast<std::size_t>(i)];
    telemetry.base.w_B[i] = s.w_B[static_cast<std::size_t>(i)];
    telemetry.external_force_W[i] = s.external_force_W[static_cast<std::size_t>(i)];
    telemetry.external_torque_W[i] = s.external_torque_W[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < 4; ++i) telemetry.base.quat_WB[i] = s.quat_WB[static_cast<std::size_t>(i)];
  for (std::size_t j = 0; j < s.q.size(); ++j) {
    telemetry.joints.q[j] = s.q[j];
    telemetry.joints.qd[j] = s.qd[j];
    telemetry.joints.tau[j] = s.tau[j];
  }
  for (std::size_t leg = 0; leg < 4; ++leg) {
    for (std::size_t k = 0; k < 3; ++k) telemetry.f_W[leg][k] = s.f_W[leg][k];
    telemetry.contact[leg] = s.contact[leg];
  }
  Encode(s.wbc, &telemetry.wbc);
  Encode(s.mpc, &telemetry.mpc);
  telemetry.faults = s.faults;
  dds::CopyText(s.fault_text, telemetry.fault_text);
  telemetry.last_session = last_session_;
  telemetry.last_sequence = last_sequence_;
  telemetry.applied_command_id = s.applied_command_id;
  if (hooks_.map_intake != nullptr) {
    const MapIntakeStats maps = hooks_.map_intake->stats();
    telemetry.maps.received = maps.received;
    telemetry.maps.accepted = maps.accepted;
    telemetry.maps.refused = maps.refused;
    telemetry.maps.last_accepted_sequence = maps.last_accepted_sequence;
    telemetry.maps.last_refusal = static_cast<surefoot_MapRefusal>(maps.last_refusal);
  }
  if (hooks_.map_source != nullptr) telemetry.maps.published = hooks_.map_source->published();
  if (endpoints_->telemetry.Write(telemetry) == DDS_RETCODE_OK) {
    stats_.telemetry_published.fetch_add(1);
  }

  // The supervisor's latest probe report, if it is new.
  if (hooks_.probe_reports == nullptr || !hooks_.probe_reports->Fetch()) return;
  const ProbeReportData& report = hooks_.probe_reports->latest();
  if (report.count == probe_reports_seen_) return;
  if (report.count > probe_reports_seen_ + 1) {
    stats_.probe_reports_lost.fetch_add(report.count - probe_reports_seen_ - 1);
  }
  probe_reports_seen_ = report.count;
  std::array<surefoot_Vector3, ProbeReportData::kMaxEnvelope> envelope{};
  std::array<surefoot_Vector3, ProbeReportData::kMaxAlternatives> alternatives{};
  const int num_envelope = std::clamp(report.num_envelope, 0, ProbeReportData::kMaxEnvelope);
  const int num_alternatives =
      std::clamp(report.num_alternatives, 0, ProbeReportData::kMaxAlternatives);
  for (int i = 0; i < num_envelope; ++i) {
    const auto& f = report.grf_envelope_W[static_cast<std::size_t>(i)];
    envelope[static_cast<std::size_t>(i)] = {f[0], f[1], f[2]};
  }
  for (int i = 0; i < num_alternatives; ++i) {
    const auto& p = report.alternatives_W[static_cast<std::size_t>(i)];
    alternatives[static_cast<std::size_t>(i)] = {p[0], p[1], p[2]};
  }
  surefoot_ProbeReport out{};
  out.stamp_ns = WallClockNs();
  out.stride = report.stride;
  out.leg = report.leg;
  out.p_WF = {report.p_WF[0], report.p_WF[1], report.p_WF[2]};
  out.grf_envelope_W = {static_cast<std::uint32_t>(num_envelope),
                        static_cast<std::uint32_t>(num_envelope), envelope.data(), false};
  out.result = static_cast<surefoot_ProbeResult>(report.result);
  out.displacement = report.displacement;
  out.alternatives_W = {static_cast<std::uint32_t>(num_alternatives),
                        static_cast<std::uint32_t>(num_alternatives), alternatives.data(), false};
  if (endpoints_->probe_reports.Write(out) == DDS_RETCODE_OK) {
    stats_.probe_reports_published.fetch_add(1);
  }
  if (report.result == ProbeOutcome::kCollapsed) {
    const int leg = std::clamp(report.leg, 0, 3);
    std::ostringstream text;
    text << "leg " << kLegNames[leg] << ": the foothold at (" << report.p_WF[0] << ", "
         << report.p_WF[1] << ", " << report.p_WF[2] << ") m collapsed (the foot moved "
         << report.displacement * 100.0 << " cm)";
    PublishEvent(surefoot_EVENT_COLLAPSE_DETECTED, leg, text.str());
  }
}

}  // namespace surefoot::daemon
