#include "daemon/dds_bridge.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "daemon/async_log.h"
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
static_assert(static_cast<int>(RefusalReason::kSuperseded) == surefoot_REASON_SUPERSEDED);
static_assert(std::is_trivially_copyable_v<CommandRequest>);
static_assert(static_cast<int>(GoalKind::kTarget) == surefoot_GOAL_TARGET);
static_assert(static_cast<int>(ProbeOutcome::kNoContact) == surefoot_PROBE_NO_CONTACT);
static_assert(ElevationMapInput::kMaxCells == surefoot_MAX_MAP_CELLS);
static_assert(ProbeReportData::kMaxEnvelope == surefoot_MAX_ENVELOPE_POINTS);
static_assert(ProbeReportData::kMaxAlternatives == surefoot_MAX_ALTERNATIVES);
static_assert(std::is_trivially_copyable_v<ValidatedCommand>);
static_assert(std::is_trivially_copyable_v<ProbeReportData>);
static_assert(std::is_trivially_copyable_v<ElevationMapInput>);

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
    if (walk.probe) {
      text << ", at the pace its probes allow";  // the speed is not its to choose
    } else {
      text << " at " << walk.speed << " m/s";
    }
    text << ", yaw rate " << walk.yaw_rate << " rad/s";
  }
  return text.str();
}

// Why `map` cannot be used, or "" if it can.
std::string CheckMap(const surefoot_ElevationMap& map) {
  std::ostringstream text;
  text << "elevation map #" << map.sequence_number << ": ";
  if (map.rows < 1 || map.cols < 1 ||
      static_cast<std::uint64_t>(map.rows) * map.cols > ElevationMapInput::kMaxCells) {
    text << "rows x cols = " << map.rows << " x " << map.cols << " is out of range: 1 to "
         << ElevationMapInput::kMaxCells << " cells";
    return text.str();
  }
  if (map.heights._length != map.rows * map.cols) {
    text << "heights has " << map.heights._length << " values, rows x cols = " << map.rows
         << " x " << map.cols << " needs " << map.rows * map.cols;
    return text.str();
  }
  if (!(std::isfinite(map.resolution) && map.resolution > 0.0 && map.resolution <= 1.0)) {
    text << "resolution = " << map.resolution << " m is out of range: (0, 1] m";
    return text.str();
  }
  for (int k = 0; k < 2; ++k) {
    if (!std::isfinite(map.origin_W[k])) {
      text << "origin_W[" << k << "] = " << map.origin_W[k] << " is not a finite number";
      return text.str();
    }
  }
  for (std::uint32_t i = 0; i < map.heights._length; ++i) {
    if (std::isinf(map.heights._buffer[i])) {
      text << "heights[" << i << "] = " << map.heights._buffer[i]
           << " is infinite (finite, or NaN for an unknown cell)";
      return text.str();
    }
  }
  return "";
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
  const IntakeLimits& intake = config.intake;
  auto require = [](const char* field, double value, double upper, const char* unit) {
    if (value > 0.0 && value <= upper) return;
    std::ostringstream text;
    text << field << " = " << value << unit << " is out of range: (0, " << upper << "]" << unit;
    throw std::invalid_argument(text.str());
  };
  require("dds.intake.writer_rate_hz", intake.writer_rate_hz, 10000.0, " Hz");
  require("dds.intake.writer_burst", intake.writer_burst, 10000.0, "");
  require("dds.intake.global_rate_hz", intake.global_rate_hz, 100000.0, " Hz");
  require("dds.intake.global_burst", intake.global_burst, 100000.0, "");
  require("dds.intake.apply_timeout", std::chrono::duration<double>(intake.apply_timeout).count(),
          60.0, " s");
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
  dds::GuardCondition intake_ready{participant};
  dds::Listener command_listener;
  std::optional<dds::Reader<surefoot_Command>> commands;
  dds::Writer<surefoot_Reply> replies;
  dds::Writer<surefoot_Telemetry> telemetry;
  dds::Writer<surefoot_ProbeReport> probe_reports;
  dds::Writer<surefoot_Event> events;
  std::optional<dds::Reader<surefoot_ElevationMap>> maps;
  std::optional<dds::ReadCondition> map_data;
  dds::WaitSet waitset{participant};

  Endpoints(const BridgeConfig& config, bool with_maps, dds::Listener::LivelinessFn on_liveliness,
            dds::Listener::DataAvailableFn on_commands)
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
    command_listener.OnDataAvailable(
        [this, on_commands = std::move(on_commands)](dds_entity_t reader) {
          on_commands(reader);
          intake_ready.Trigger();
        });
    commands.emplace(participant, command_topic,
                     dds::CommandReaderQos(config.robot, config.max_operator_lease),
                     &command_listener);
    waitset.Attach(intake_ready, 1);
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
    waitset.Detach(intake_ready);
  }
};

namespace {

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
}

void Log(const char* format, ...) __attribute__((format(printf, 1, 2)));
void Log(const char* format, ...) {
  char text[AsyncLog::kMaxLineLength + 1];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  AsyncLog::Instance().Write(text);
}

}  // namespace

DdsBridge::DdsBridge(const BridgeConfig& config, BridgeHooks hooks)
    : config_(config), hooks_(std::move(hooks)), validator_(config.limits) {
  ValidateBridgeConfig(config_);
  if (!hooks_.read_snapshot || !hooks_.request_estop || !hooks_.request_stop ||
      hooks_.commands == nullptr) {
    throw std::invalid_argument(
        "DdsBridge: read_snapshot, request_estop, request_stop and commands are required hooks");
  }
  if (hooks_.elevation_maps != nullptr) map_scratch_ = std::make_unique<ElevationMapInput>();
  global_tokens_ = config_.intake.global_burst;
  global_refilled_ns_ = SteadyNs();
  endpoints_ = std::make_unique<Endpoints>(
      config_, hooks_.elevation_maps != nullptr,
      [this](const dds_liveliness_changed_status_t& status) {
        const std::lock_guard<std::mutex> lock(liveliness_mutex_);
        liveliness_changes_.push_back({static_cast<std::int64_t>(status.last_publication_handle),
                                       status.alive_count_change});
      },
      [this](dds_entity_t reader) { Intake(reader); });
}

DdsBridge::~DdsBridge() {
  Stop();
  endpoints_.reset();  // deletes the reader (and so ends listener calls) before the members go
}

void DdsBridge::Start() {
  if (running_.exchange(true)) return;
  priority_thread_ = std::thread([this] { RunPriority(); });
  thread_ = std::thread([this] { Run(); });
}

void DdsBridge::Stop() {
  if (!running_.exchange(false)) return;
  endpoints_->waitset.SetTrigger(true);
  {
    const std::lock_guard<std::mutex> lock(priority_mutex_);
    priority_signalled_ = true;
  }
  priority_ready_.notify_all();
  thread_.join();
  priority_thread_.join();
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
  out.probing_events_published = stats_.probing_events_published.load();
  out.events_published = stats_.events_published.load();
  out.maps_received = stats_.maps_received.load();
  out.maps_refused = stats_.maps_refused.load();
  out.estops_received = stats_.estops_received.load();
  out.priority_stops = stats_.priority_stops.load();
  out.priority_replies_lost = stats_.priority_replies_lost.load();
  out.rate_limited = stats_.rate_limited.load();
  out.intake_overflows = stats_.intake_overflows.load();
  out.superseded = stats_.superseded.load();
  return out;
}

// ---- intake: Cyclone's receive thread ------------------------------------------------------

bool DdsBridge::Admit(std::int64_t writer, std::int64_t now_ns, WriterRate** rate_out) {
  const IntakeLimits& limits = config_.intake;
  // The writer's bucket (the least recently refilled one is reused for a new writer: that only
  // forgets a rate, never a command).
  WriterRate* rate = nullptr;
  WriterRate* oldest = &rates_[0];
  for (WriterRate& entry : rates_) {
    if (entry.writer == writer) {
      rate = &entry;
      break;
    }
    if (entry.refilled_ns < oldest->refilled_ns) oldest = &entry;
  }
  if (rate == nullptr) {
    rate = oldest;
    *rate = WriterRate{writer, static_cast<double>(limits.writer_burst), now_ns, 0, 0};
  }
  *rate_out = rate;
  auto refill = [now_ns](double* tokens, std::int64_t* refilled_ns, double rate_hz, int burst) {
    *tokens = std::min(static_cast<double>(burst),
                       *tokens + static_cast<double>(now_ns - *refilled_ns) * 1e-9 * rate_hz);
    *refilled_ns = now_ns;
  };
  refill(&rate->tokens, &rate->refilled_ns, limits.writer_rate_hz, limits.writer_burst);
  refill(&global_tokens_, &global_refilled_ns_, limits.global_rate_hz, limits.global_burst);
  if (rate->tokens < 1.0) return false;
  const bool quiet = rate->tokens >= 0.5 * limits.writer_burst;
  if (global_tokens_ < 1.0 && !quiet) return false;
  rate->tokens -= 1.0;
  if (global_tokens_ >= 1.0) global_tokens_ -= 1.0;
  return true;
}

void DdsBridge::Intake(dds_entity_t reader) {
  constexpr int kBatch = 32;
  std::array<void*, kBatch> samples{};
  std::array<dds_sample_info_t, kBatch> infos{};
  while (true) {
    const dds_return_t taken = dds_take(reader, samples.data(), infos.data(), kBatch, kBatch);
    if (taken <= 0) return;
    bool priority = false;
    for (dds_return_t i = 0; i < taken; ++i) {
      const dds_sample_info_t& info = infos[static_cast<std::size_t>(i)];
      if (!info.valid_data) continue;
      const auto& command =
          *static_cast<const surefoot_Command*>(samples[static_cast<std::size_t>(i)]);
      stats_.commands_received.fetch_add(1, std::memory_order_relaxed);
      Arrival arrival;
      arrival.index = ++arrivals_;
      arrival.writer = static_cast<std::int64_t>(info.publication_handle);
      arrival.arrived_ns = SteadyNs();
      arrival.request.session = command.session;
      arrival.request.sequence_number = command.sequence_number;
      arrival.request.stamp_ns = command.stamp_ns;
      arrival.request.writer = arrival.writer;
      arrival.request.kind = static_cast<int>(command.kind);
      arrival.request.walk = Decode(command.walk);
      std::memcpy(arrival.origin, command.origin, sizeof(arrival.origin) - 1);

      const bool estop = command.kind == surefoot_CMD_ESTOP;
      const bool owner_stop = command.kind == surefoot_CMD_STOP && arrival.writer != 0 &&
                              arrival.writer == walk_owner_.load(std::memory_order_acquire);
      if (estop || owner_stop) {
        // Acted on first, before anything that could fail or wait.
        if (estop) {
          arrival.request_count = hooks_.request_estop();
          estops_requested_.store(arrival.request_count, std::memory_order_release);
          stats_.estops_received.fetch_add(1, std::memory_order_relaxed);
        } else {
          arrival.request_count = hooks_.request_stop();
          stops_requested_.store(arrival.request_count, std::memory_order_release);
          arrival.was_walking_owner = true;
          // The walk it stops is no longer watched: losing its writer now changes nothing.
          walk_owner_.store(0, std::memory_order_release);
          stats_.priority_stops.fetch_add(1, std::memory_order_relaxed);
        }
        priority_index_.store(arrival.index, std::memory_order_release);
        arrival.arrival_cycle = hooks_.rt_cycles ? hooks_.rt_cycles() : 0;
        if (!priority_.Push(arrival)) {
          stats_.priority_replies_lost.fetch_add(1, std::memory_order_relaxed);
        }
        priority = true;
        continue;
      }
      WriterRate* rate = nullptr;
      if (!Admit(arrival.writer, arrival.arrived_ns, &rate)) {
        stats_.rate_limited.fetch_add(1, std::memory_order_relaxed);
        ++rate->dropped;
        // At most one reply a second says so; the others are dropped unanswered.
        if (arrival.arrived_ns - rate->noticed_ns < 1'000'000'000) continue;
        rate->noticed_ns = arrival.arrived_ns;
        arrival.rate_limited = true;
        arrival.dropped = rate->dropped;
      }
      if (!intake_.Push(arrival)) stats_.intake_overflows.fetch_add(1, std::memory_order_relaxed);
    }
    dds_return_loan(reader, samples.data(), taken);
    if (priority) {
      {
        const std::lock_guard<std::mutex> lock(priority_mutex_);
        priority_signalled_ = true;
      }
      priority_ready_.notify_one();
    }
  }
}

// ---- the estop thread: replies to e-stops and priority stops --------------------------------

void DdsBridge::RunPriority() {
  while (running_.load(std::memory_order_acquire)) {
    {
      std::unique_lock<std::mutex> lock(priority_mutex_);
      priority_ready_.wait_for(lock, std::chrono::milliseconds(100),
                               [this] { return priority_signalled_; });
      priority_signalled_ = false;
    }
    Arrival arrival;
    while (priority_.Pop(&arrival)) {
      const bool estop = arrival.request.kind == surefoot_CMD_ESTOP;
      // The reply follows the state it claims: the rt cycle that took the request.
      const auto deadline = steady_clock::now() + std::chrono::milliseconds(500);
      bool taken = false;
      while (true) {
        hooks_.read_snapshot(&priority_snapshot_);
        taken = estop ? priority_snapshot_.estops_taken >= arrival.request_count
                      : priority_snapshot_.stops_taken >= arrival.request_count;
        if (taken || steady_clock::now() > deadline) break;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      const RobotSnapshot& s = priority_snapshot_;
      const std::uint64_t cycle = estop ? s.estop_cycle : s.stop_cycle;
      std::ostringstream text;
      if (!taken) {
        text << (estop ? "e-stop" : "stop") << " requested from the rt loop, which did not take "
             << "it within 0.5 s (is it running?)";
      } else if (estop) {
        text << "accepted: e-stop: damping, latched until reset, in rt cycle " << cycle << " ("
             << cycle - std::min(cycle, arrival.arrival_cycle) << " after the cycle completed "
             << "when it arrived)";
      } else {
        text << "accepted: stop: the walk ends its swing in progress, then stands (taken in rt "
             << "cycle " << cycle << ", " << cycle - std::min(cycle, arrival.arrival_cycle)
             << " after the cycle completed when it arrived)";
      }
      Reply(arrival, taken, taken ? RefusalReason::kNone : RefusalReason::kUnavailable,
            text.str(), s.mode, 0);
      if (taken) {
        stats_.commands_accepted.fetch_add(1, std::memory_order_relaxed);
      } else {
        stats_.commands_refused.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }
}

// ---- the dds thread ----------------------------------------------------------------------------

void DdsBridge::Run() {
  const auto period = std::chrono::duration_cast<nanoseconds>(
      std::chrono::duration<double>(1.0 / config_.telemetry_rate_hz));
  auto next_tick = steady_clock::now();
  std::array<dds_attach_t, 4> triggered{};
  while (running_.load(std::memory_order_acquire)) {
    // While a command waits to be taken, look again every millisecond.
    auto wake = next_tick;
    if (awaited_) wake = std::min(wake, steady_clock::now() + std::chrono::milliseconds(1));
    endpoints_->waitset.Wait(wake - steady_clock::now(), triggered);
    endpoints_->intake_ready.Take();
    // Liveliness changes are taken before the commands: a loss is then handled before any
    // command its writer sent (they are refused: its writer is gone).
    endpoints_->liveliness_changed.Take();
    HandleLiveliness(TakeLivelinessChanges());
    if (awaited_) CheckAwaited();
    Arrival arrival;
    while (!awaited_ && intake_.Pop(&arrival)) HandleArrival(arrival);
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

void DdsBridge::StopLostOperator(std::int64_t writer) {
  walk_owner_.store(0, std::memory_order_release);
  stops_requested_.store(hooks_.request_stop(), std::memory_order_release);
  stats_.operator_losses.fetch_add(1);
  std::ostringstream text;
  text << "the walking operator (" << walk_origin_ << ", session " << std::hex << std::showbase
       << walk_session_ << ", writer " << writer << ") is no longer alive: stop and stand";
  if (config_.log) Log("surefootd: dds: %s", text.str().c_str());
  PublishEvent(surefoot_EVENT_OPERATOR_LOST, -1, text.str());
}

void DdsBridge::HandleLiveliness(const std::vector<LivelinessChange>& changes) {
  for (const LivelinessChange& change : changes) {
    auto lost = std::find(lost_writers_.begin(), lost_writers_.end(), change.writer);
    if (change.alive_change > 0) {
      if (lost != lost_writers_.end()) lost_writers_.erase(lost);
      continue;
    }
    if (change.alive_change == 0) continue;
    if (lost == lost_writers_.end()) {
      lost_writers_.push_back(change.writer);
      if (lost_writers_.size() > 1024) lost_writers_.erase(lost_writers_.begin());
    }
    if (change.writer == walk_owner_.load(std::memory_order_acquire)) {
      StopLostOperator(change.writer);
    }
  }
}

void DdsBridge::Reply(const Arrival& arrival, bool accepted, RefusalReason reason,
                      const std::string& text, OperatorMode mode, std::uint64_t command_id) {
  surefoot_Reply reply{};
  reply.session = arrival.request.session;
  reply.sequence_number = arrival.request.sequence_number;
  reply.kind = static_cast<surefoot_CommandKind>(arrival.request.kind);
  reply.accepted = accepted;
  reply.reason = static_cast<surefoot_RefusalReason>(reason);
  dds::CopyText(text, reply.text);
  reply.mode = static_cast<surefoot_Mode>(mode);
  reply.stamp_ns = WallClockNs();
  reply.command_id = command_id;
  const dds_return_t written = endpoints_->replies.Write(reply);
  if (config_.log) {
    Log("surefootd: dds: %s #%llu from %s (session %#llx): %s%s%s",
        std::string(dds::CommandKindName(reply.kind)).c_str(),
        static_cast<unsigned long long>(arrival.request.sequence_number), arrival.origin,
        static_cast<unsigned long long>(arrival.request.session), accepted ? "" : "refused: ",
        text.c_str(), written == DDS_RETCODE_OK ? "" : " (the reply could not be written)");
  }
}

void DdsBridge::HandleArrival(const Arrival& arrival) {
  auto refuse = [&](RefusalReason reason, const std::string& text, OperatorMode mode) {
    if (reason == RefusalReason::kSuperseded) stats_.superseded.fetch_add(1);
    stats_.commands_refused.fetch_add(1);
    Reply(arrival, false, reason, text, mode, 0);
  };
  hooks_.read_snapshot(&snapshot_);
  if (arrival.rate_limited) {
    std::ostringstream text;
    text << "this DDS writer sends commands faster than its limit of "
         << config_.intake.writer_rate_hz << " per second (bursts of "
         << config_.intake.writer_burst << "), or all writers together faster than "
         << config_.intake.global_rate_hz << " per second: " << arrival.dropped
         << " of its commands dropped so far, at most one reply a second (estop is never "
            "limited)";
    refuse(RefusalReason::kRateLimited, text.str(), snapshot_.mode);
    return;
  }
  if (arrival.index < priority_index_.load(std::memory_order_acquire)) {
    refuse(RefusalReason::kSuperseded,
           "superseded: an e-stop or the walking operator's stop that arrived after it took "
           "effect first; not carried out",
           snapshot_.mode);
    return;
  }
  if (std::find(lost_writers_.begin(), lost_writers_.end(), arrival.writer) !=
      lost_writers_.end()) {
    refuse(RefusalReason::kSuperseded,
           "superseded: its writer's liveliness was lost before it was handled; not carried out",
           snapshot_.mode);
    return;
  }
  RobotContext robot;
  robot.now_ns = WallClockNs();
  // An e-stop asked for and not latched yet: the robot is as good as in FAULT.
  const std::uint64_t estops = estops_requested_.load(std::memory_order_acquire);
  robot.mode = estops > snapshot_.estops_taken ? OperatorMode::kFault : snapshot_.mode;
  robot.p_WB = {snapshot_.p_WB[0], snapshot_.p_WB[1]};
  robot.walk_probe = snapshot_.walk.probe;
  const Verdict verdict = validator_.Validate(arrival.request, robot);
  if (!verdict.accepted) {
    refuse(verdict.reason, verdict.text, robot.mode);
    return;
  }
  ValidatedCommand command = verdict.command;
  command.id = handed_off_ + 1;
  command.stops_seen = stops_requested_.load(std::memory_order_acquire);
  if (!hooks_.commands->Push(command)) {
    refuse(RefusalReason::kUnavailable, "the supervisor's command queue is full; not carried out",
           robot.mode);
    return;
  }
  ++handed_off_;
  Awaited awaited;
  awaited.arrival = arrival;
  awaited.command = command;
  awaited.text = "accepted: " + Describe(command);
  awaited.estops_seen = estops;
  awaited.deadline = steady_clock::now() + config_.intake.apply_timeout;
  awaited_ = std::move(awaited);
  CheckAwaited();
}

void DdsBridge::CheckAwaited() {
  hooks_.read_snapshot(&snapshot_);
  Awaited& awaited = *awaited_;
  const std::uint64_t id = awaited.command.id;
  const bool applied = snapshot_.applied_command_id >= id;
  const bool superseded = snapshot_.superseded_command_id >= id;
  const bool estopped = snapshot_.estops_taken > awaited.estops_seen ||
                        estops_requested_.load(std::memory_order_acquire) > awaited.estops_seen;
  if (!applied && !superseded && steady_clock::now() < awaited.deadline) return;
  const Arrival& arrival = awaited.arrival;
  // The rt loop drops what it is asked while a fault is latched, except the reset itself.
  const bool dropped_by_fault = snapshot_.mode == OperatorMode::kFault &&
                                awaited.command.kind != CommandKind::kReset;
  if (applied && !estopped && !dropped_by_fault) {
    stats_.commands_accepted.fetch_add(1);
    last_session_ = arrival.request.session;
    last_sequence_ = arrival.request.sequence_number;
    if (awaited.command.kind == CommandKind::kWalk) {
      walk_owner_.store(arrival.writer, std::memory_order_release);
      walk_session_ = arrival.request.session;
      walk_origin_ = arrival.origin;
    } else {
      walk_owner_.store(0, std::memory_order_release);
    }
    Reply(arrival, true, RefusalReason::kNone, awaited.text, snapshot_.mode, id);
    // Its writer was lost while the walk waited to be taken: stop it at once.
    if (awaited.command.kind == CommandKind::kWalk &&
        std::find(lost_writers_.begin(), lost_writers_.end(), arrival.writer) !=
            lost_writers_.end()) {
      StopLostOperator(arrival.writer);
    }
  } else if (applied || superseded) {
    stats_.superseded.fetch_add(1);
    stats_.commands_refused.fetch_add(1);
    Reply(arrival, false, RefusalReason::kSuperseded,
          estopped || dropped_by_fault
              ? "superseded: an e-stop (or a fault) took effect before it; not carried out"
              : "superseded: a stop that arrived after it took effect first; not carried out",
          snapshot_.mode, id);
  } else {
    stats_.commands_refused.fetch_add(1);
    std::ostringstream text;
    text << "not carried out: the controller did not take it within "
         << std::chrono::duration<double>(config_.intake.apply_timeout).count()
         << " s (is surefootd shutting down?)";
    Reply(arrival, false, RefusalReason::kUnavailable, text.str(), snapshot_.mode, id);
  }
  awaited_.reset();
}

void DdsBridge::HandleMaps() {
  if (!endpoints_->maps) return;
  endpoints_->maps->TakeEach([&](const surefoot_ElevationMap& map, const dds_sample_info_t&) {
    stats_.maps_received.fetch_add(1);
    const std::string problem = CheckMap(map);
    if (!problem.empty()) {
      // At most one line per 100 refusals: a broken mapper must not flood the log.
      if (config_.log && stats_.maps_refused.load() % 100 == 0) {
        Log("surefootd: dds: map refused: %s", problem.c_str());
      }
      stats_.maps_refused.fetch_add(1);
      return;
    }
    ElevationMapInput& out = *map_scratch_;
    out.count = ++maps_accepted_;
    out.stamp_ns = map.stamp_ns;
    out.sequence_number = map.sequence_number;
    out.resolution = map.resolution;
    out.origin_W = {map.origin_W[0], map.origin_W[1]};
    out.rows = static_cast<int>(map.rows);
    out.cols = static_cast<int>(map.cols);
    std::copy(map.heights._buffer, map.heights._buffer + map.heights._length, out.heights.begin());
    hooks_.elevation_maps->Write(out);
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
  if (endpoints_->telemetry.Write(telemetry) == DDS_RETCODE_OK) {
    stats_.telemetry_published.fetch_add(1);
  }

  // The probing walk's reports and events, every one in order.
  if (!hooks_.next_probing_record) return;
  ProbingRecordData record;
  while (hooks_.next_probing_record(&record)) {
    if (!record.is_report) {
      record.text.back() = '\0';
      PublishEvent(record.event_kind, record.leg, record.text.data());
      stats_.probing_events_published.fetch_add(1);
      continue;
    }
    PublishProbeReport(record.report);
  }
}

void DdsBridge::PublishProbeReport(const ProbeReportData& report) {
  using Points = std::array<surefoot_Vector3, ProbeReportData::kMaxEnvelope>;
  auto copy = [](const auto& from, int n, auto* to) {
    for (int i = 0; i < n; ++i) {
      const auto& f = from[static_cast<std::size_t>(i)];
      (*to)[static_cast<std::size_t>(i)] = {f[0], f[1], f[2]};
    }
  };
  Points envelope{};
  Points applied{};
  std::array<surefoot_Vector3, ProbeReportData::kMaxAlternatives> alternatives{};
  const int num_envelope = std::clamp(report.num_envelope, 0, ProbeReportData::kMaxEnvelope);
  const int num_applied = std::clamp(report.num_applied, 0, ProbeReportData::kMaxEnvelope);
  const int num_alternatives =
      std::clamp(report.num_alternatives, 0, ProbeReportData::kMaxAlternatives);
  copy(report.grf_envelope_W, num_envelope, &envelope);
  copy(report.applied_W, num_applied, &applied);
  copy(report.alternatives_W, num_alternatives, &alternatives);
  surefoot_ProbeReport out{};
  out.stamp_ns = WallClockNs();
  out.stride = report.stride;
  out.leg = report.leg;
  out.attempt = report.attempt;
  out.point = report.point;
  out.p_WF = {report.p_WF[0], report.p_WF[1], report.p_WF[2]};
  out.target_W = {report.target_W[0], report.target_W[1], report.target_W[2]};
  out.grf_envelope_W = {static_cast<std::uint32_t>(num_envelope),
                        static_cast<std::uint32_t>(num_envelope), envelope.data(), false};
  out.applied_W = {static_cast<std::uint32_t>(num_applied), static_cast<std::uint32_t>(num_applied),
                   applied.data(), false};
  out.result = static_cast<surefoot_ProbeResult>(report.result);
  out.displacement = report.displacement;
  out.alternatives_W = {static_cast<std::uint32_t>(num_alternatives),
                        static_cast<std::uint32_t>(num_alternatives), alternatives.data(), false};
  if (endpoints_->probe_reports.Write(out) == DDS_RETCODE_OK) {
    stats_.probe_reports_published.fetch_add(1);
  }
}

}  // namespace surefoot::daemon
