#pragma once
/// @file
/// surefootd's DDS bridge (library surefoot::dds_bridge). Commands (topic surefoot_command in
/// the robot's partition) take three steps, so that nothing can starve an e-stop:
///  - intake, on Cyclone's receive thread (the command reader's data-available listener), as
///    each sample arrives: an e-stop goes to `request_estop` at once (RtScheduler::RequestEStop:
///    the rt loop latches it in the first cycle that starts after it), without any check, session
///    table or rate limit: damping is always the safe answer. So does a stop from the writer
///    whose walk is in progress (`request_stop`, RtScheduler::RequestStop). Both go to the
///    priority queue; every other command is rate-limited per DDS writer and overall
///    (IntakeLimits) and goes, in arrival order, to the intake queue. Nothing here logs, waits or
///    validates;
///  - the `estop` thread answers the priority queue: each reply once the rt loop's state shows
///    the e-stop latched (or the stop taken), naming the rt cycle;
///  - the `dds` thread takes the intake queue in order: a command that arrived before a later
///    e-stop or priority stop is superseded (its reply says so); any other is validated
///    (CommandValidator) against the robot's mode (FAULT while an e-stop it asked for is not yet
///    latched), and an accepted one is handed to the supervisor (CommandQueue, in order, never
///    merged). The reply is sent once the supervisor reports the command taken by the rt loop
///    (accepted), superseded by a later stop, or not taken within IntakeLimits::apply_timeout;
///    the next command is validated only then, against the mode the previous one left.
/// The `dds` thread also watches the liveliness of the operator whose walk is in progress: when
/// that writer stops being alive (the client exited, crashed, lost the network or froze for its
/// lease), the bridge stops the walk directly (`request_stop`) and publishes
/// EVENT_OPERATOR_LOST; publishes telemetry at a configured rate from the robot's snapshot,
/// events (mode changes, faults raised and cleared, return-safe, collapses) and the supervisor's
/// probe reports; takes elevation maps, checks them, and hands them on through a TripleBuffer.
/// Nothing from DDS reaches the real-time threads: only plain values through wait-free hand-offs
/// (daemon/wait_free.h, daemon/spsc_queue.h) and the schedulers' request counters. Log lines go
/// through AsyncLog (daemon/async_log.h): a slow stderr costs log lines, never commands.

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/command_validator.h"
#include "daemon/spsc_queue.h"
#include "daemon/wait_free.h"

namespace surefoot::daemon {

/// Timing of one loop as telemetry reports it: a value.
struct BridgeLoopTiming {
  std::chrono::nanoseconds period{0};
  std::uint64_t cycles = 0;
  std::uint64_t deadline_misses = 0;
  std::chrono::nanoseconds cycle_time_p50{0};
  std::chrono::nanoseconds cycle_time_p99{0};
  std::chrono::nanoseconds cycle_time_max{0};
};

/// What the bridge publishes of the robot: a value, filled on the bridge thread by
/// BridgeHooks::read_snapshot. Frames: W odometry, B base; order FR, FL, RR, RL; joint 3 * leg
/// + (hip, thigh, calf). NaN where the daemon has no estimate yet.
struct RobotSnapshot {
  std::chrono::nanoseconds time{0};  ///< controller time of the state (monotonic or simulated)
  std::uint64_t cycle = 0;           ///< rt cycles so far
  OperatorMode mode = OperatorMode::kDamped;
  WalkRequest walk;                  ///< the walk being executed (in kWalking)
  std::array<double, 3> p_WB{};      ///< m
  std::array<double, 4> quat_WB{1.0, 0.0, 0.0, 0.0};  ///< (w, x, y, z)
  std::array<double, 3> v_WB{};      ///< m/s, in W
  std::array<double, 3> w_B{};       ///< rad/s, in B
  std::array<double, 12> q{};        ///< rad
  std::array<double, 12> qd{};       ///< rad/s
  std::array<double, 12> tau{};      ///< N m, measured
  std::array<std::array<double, 3>, 4> f_W{};  ///< N, estimated foot contact forces, in W
  std::array<bool, 4> contact{};
  std::array<double, 3> external_force_W{};   ///< N
  std::array<double, 3> external_torque_W{};  ///< N m
  BridgeLoopTiming wbc;
  BridgeLoopTiming mpc;
  std::uint32_t faults = 0;  ///< bit set of latched faults (daemon::FaultBit)
  std::string fault_text;    ///< the latched faults for people ("" when none)
  /// ValidatedCommand::id of the last command the supervisor acted on (0: none yet). Clients
  /// tell from it that their command took effect (surefootctl walk relies on it).
  std::uint64_t applied_command_id = 0;
  /// ValidatedCommand::id of the last command superseded by a direct stop (0: none yet).
  std::uint64_t superseded_command_id = 0;
  /// The rt loop's direct requests taken so far (DaemonState::estops_taken, stops_taken) and
  /// the cycle that took the latest of each.
  std::uint64_t estops_taken = 0;
  std::uint64_t estop_cycle = 0;
  std::uint64_t stops_taken = 0;
  std::uint64_t stop_cycle = 0;
};

enum class ProbeOutcome : std::uint8_t { kSafe = 0, kCollapsed, kNoContact };  ///< IDL ProbeResult

/// One probe's report of the probing walk: a trivially copyable value.
struct ProbeReportData {
  static constexpr int kMaxEnvelope = 16;
  static constexpr int kMaxAlternatives = 8;

  std::uint64_t stride = 0;
  int leg = 0;                       ///< 0..3
  int attempt = 0;                   ///< 0: the TO's foothold; k: the k-th alternative
  int point = 0;                     ///< 0: the foothold; k: the k-th probe-around point
  std::array<double, 3> p_WF{};      ///< m, where the foot made contact, in W
  std::array<double, 3> target_W{};  ///< m, where it was sent, in W
  int num_envelope = 0;              ///< [0, kMaxEnvelope]
  std::array<std::array<double, 3>, kMaxEnvelope> grf_envelope_W{};  ///< N, in W
  int num_applied = 0;               ///< holds completed, [0, kMaxEnvelope]
  std::array<std::array<double, 3>, kMaxEnvelope> applied_W{};  ///< N, estimated, in W
  ProbeOutcome result = ProbeOutcome::kSafe;
  double displacement = 0.0;         ///< m, largest foot displacement while probing
  int num_alternatives = 0;          ///< [0, kMaxAlternatives]
  std::array<std::array<double, 3>, kMaxAlternatives> alternatives_W{};  ///< m, in W
};

/// One item of the probing walk's record as the bridge publishes it: a probe report, or an event
/// (an IDL EventKind and a line of text). A trivially copyable value.
struct ProbingRecordData {
  bool is_report = false;
  ProbeReportData report;
  int event_kind = 0;  ///< surefoot_EventKind
  int leg = -1;
  std::array<char, 192> text{};  ///< NUL-terminated
};

/// A checked elevation map as the bridge hands it on: a trivially copyable value (about 256 KiB;
/// keep it off the stack). Cell (i, j) has its centre at origin_W + (i, j) * resolution in W,
/// its height (m in W) at heights[i * cols + j], NaN where unknown.
struct ElevationMapInput {
  static constexpr int kMaxCells = 65536;

  std::uint64_t count = 0;  ///< maps accepted so far (1 for the first)
  std::int64_t stamp_ns = 0;
  std::uint64_t sequence_number = 0;
  double resolution = 0.0;  ///< m, (0, 1]
  std::array<double, 2> origin_W{};
  int rows = 0;
  int cols = 0;
  std::array<float, kMaxCells> heights{};
};

/// How the bridge reaches the rest of the daemon (the daemon wires these; tests wire fakes).
/// The buffers must outlive the bridge.
struct BridgeHooks {
  /// Bridge thread: the robot's latest state (e.g. from RtScheduler::ReadState and the
  /// supervisor's state). Required.
  std::function<void(RobotSnapshot*)> read_snapshot;
  /// Cyclone's receive thread, for each e-stop as it arrives: must reach the rt thread at once
  /// (RtScheduler::RequestEStop); returns the count of e-stop requests that
  /// RobotSnapshot::estops_taken reaches once this one is latched. Required; quick, no lock
  /// that the rt side holds.
  std::function<std::uint64_t()> request_estop;
  /// The same for a direct stop of the walk in progress (RtScheduler::RequestStop; returns the
  /// count for RobotSnapshot::stops_taken). Required.
  std::function<std::uint64_t()> request_stop;
  /// Any thread: rt cycles completed so far (RtScheduler::cycles), for the e-stop's reply.
  /// Null: 0.
  std::function<std::uint64_t()> rt_cycles;
  /// Validated commands, in order; the bridge is the producer, the supervisor the consumer.
  /// Required.
  CommandQueue* commands = nullptr;
  /// Bridge thread: the probing walk's next record, in order (false: none waiting). Null: none
  /// are published.
  std::function<bool(ProbingRecordData*)> next_probing_record;
  /// Checked elevation maps; the bridge writes. Null: maps are not subscribed.
  TripleBuffer<ElevationMapInput>* elevation_maps = nullptr;
};

/// Limits of the command intake: a value. An e-stop, and a stop from the writer whose walk is in
/// progress, are never limited.
struct IntakeLimits {
  double writer_rate_hz = 20.0;   ///< commands per second one DDS writer may send, (0, 10000]
  int writer_burst = 20;          ///< of which this many at once, [1, 10000]
  /// Commands per second from all writers together, (0, 100000]; a writer that has used less
  /// than half its own burst passes even when this is exhausted (a flood from others must not
  /// starve a quiet operator).
  double global_rate_hz = 500.0;
  int global_burst = 500;         ///< [1, 100000]
  /// How long an accepted command may wait to be taken by the rt loop before its reply says it
  /// was not carried out, (0, 60 s].
  std::chrono::nanoseconds apply_timeout = std::chrono::seconds(1);
};

/// The bridge's settings: a value.
struct BridgeConfig {
  std::string robot = "aliengo";     ///< the DDS partition (see dds::ValidateRobotName)
  int domain = -1;                   ///< DDS domain id; -1: the configured default
  double telemetry_rate_hz = 50.0;   ///< (0, 1000]
  /// The longest liveliness lease the command reader accepts from an operator, (0, 10 s].
  std::chrono::nanoseconds max_operator_lease = std::chrono::seconds(1);
  CommandLimits limits;
  IntakeLimits intake;
  bool log = true;                   ///< one log line per command and per operator loss
};

/// Throws std::invalid_argument naming the field ("dds.telemetry_rate_hz",
/// "dds.intake.writer_rate_hz"), the value and the allowed range (and as ValidateCommandLimits,
/// dds::ValidateRobotName).
void ValidateBridgeConfig(const BridgeConfig& config);

/// Counters of the bridge: a value.
struct BridgeStats {
  std::uint64_t commands_received = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_refused = 0;
  std::uint64_t operator_losses = 0;       ///< internal stops issued
  std::uint64_t telemetry_published = 0;
  std::uint64_t telemetry_late = 0;        ///< ticks that started a whole period late
  std::uint64_t probe_reports_published = 0;
  std::uint64_t probing_events_published = 0;  ///< probe phases, collapses, stops
  std::uint64_t events_published = 0;
  std::uint64_t maps_received = 0;
  std::uint64_t maps_refused = 0;
  std::uint64_t estops_received = 0;       ///< acted on as they arrived
  std::uint64_t priority_stops = 0;        ///< walking operators' stops acted on as they arrived
  std::uint64_t priority_replies_lost = 0; ///< priority replies not sent (their queue was full)
  std::uint64_t rate_limited = 0;          ///< commands dropped by IntakeLimits
  std::uint64_t intake_overflows = 0;      ///< commands dropped because the intake queue was full
  std::uint64_t superseded = 0;            ///< replied superseded
};

/// The bridge: an identity (non-copyable). Construction creates its DDS participant and
/// endpoints (the intake runs from then on); Start runs the threads; Stop (or destruction) ends
/// them.
class DdsBridge {
 public:
  /// Throws std::invalid_argument (ValidateBridgeConfig, a missing required hook) or
  /// dds::DdsError (participant or endpoints refused, e.g. by the security plugins).
  DdsBridge(const BridgeConfig& config, BridgeHooks hooks);
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;
  ~DdsBridge();

  /// Starts the `dds` and `estop` threads (once). E-stops are acted on from construction on.
  void Start();
  /// Ends the threads after their current step and joins them. Idempotent.
  void Stop();

  BridgeStats stats() const;

 private:
  struct Endpoints;
  struct LivelinessChange {
    std::int64_t writer;  // dds_instance_handle_t of the writer
    int alive_change;
  };
  // One command as the intake took it: a trivially copyable value.
  struct Arrival {
    std::uint64_t index = 0;           // arrival order, from 1
    std::int64_t writer = 0;
    std::int64_t arrived_ns = 0;       // steady clock
    std::uint64_t arrival_cycle = 0;   // rt cycles completed when it arrived
    std::uint64_t request_count = 0;   // e-stop / stop: the count the rt loop must take
    bool was_walking_owner = false;    // a stop: from the writer whose walk was in progress
    bool rate_limited = false;
    std::uint64_t dropped = 0;         // rate_limited: this writer's commands dropped so far
    CommandRequest request;
    char origin[64] = {};
  };
  struct WriterRate {
    std::int64_t writer = 0;
    double tokens = 0.0;
    std::int64_t refilled_ns = 0;
    std::int64_t noticed_ns = 0;  // last rate-limited reply
    std::uint64_t dropped = 0;
  };
  // The accepted command the dds thread waits for.
  struct Awaited {
    Arrival arrival;
    ValidatedCommand command;
    std::string text;
    std::uint64_t estops_seen = 0;
    std::chrono::steady_clock::time_point deadline;
  };

  void Intake(dds_entity_t reader);      // Cyclone's thread
  bool Admit(std::int64_t writer, std::int64_t now_ns, WriterRate** rate);  // Cyclone's thread
  void RunPriority();                    // estop thread
  void Run();                            // dds thread
  std::vector<LivelinessChange> TakeLivelinessChanges();
  void HandleArrival(const Arrival& arrival);
  void CheckAwaited();
  void HandleLiveliness(const std::vector<LivelinessChange>& changes);
  void StopLostOperator(std::int64_t writer);
  void HandleMaps();
  void Tick();
  void PublishEvent(int kind, int leg, const std::string& text);
  void PublishProbeReport(const ProbeReportData& report);
  void Reply(const Arrival& arrival, bool accepted, RefusalReason reason, const std::string& text,
             OperatorMode mode, std::uint64_t command_id);

  BridgeConfig config_;
  BridgeHooks hooks_;
  CommandValidator validator_;
  RobotSnapshot snapshot_;        // dds thread
  RobotSnapshot priority_snapshot_;  // estop thread
  std::unique_ptr<ElevationMapInput> map_scratch_;

  // Intake (Cyclone's listener thread) -> estop and dds threads.
  SpscQueue<Arrival, 64> priority_;
  SpscQueue<Arrival, 256> intake_;
  std::array<WriterRate, 256> rates_{};  // Cyclone's thread only
  double global_tokens_ = 0.0;
  std::int64_t global_refilled_ns_ = 0;
  std::uint64_t arrivals_ = 0;           // Cyclone's thread only
  std::atomic<std::uint64_t> priority_index_{0};  // arrival index of the latest priority command
  std::atomic<std::uint64_t> estops_requested_{0};
  std::atomic<std::uint64_t> stops_requested_{0};
  std::atomic<std::int64_t> walk_owner_{0};  // writer of the walk in progress; 0: none
  std::mutex priority_mutex_;
  std::condition_variable priority_ready_;
  bool priority_signalled_ = false;  // guarded by priority_mutex_

  std::mutex liveliness_mutex_;
  std::vector<LivelinessChange> liveliness_changes_;  // guarded by liveliness_mutex_
  std::unique_ptr<Endpoints> endpoints_;

  // dds thread only.
  std::uint64_t handed_off_ = 0;
  std::optional<Awaited> awaited_;
  std::vector<std::int64_t> lost_writers_;  // writers whose liveliness was lost
  std::uint64_t walk_session_ = 0;
  std::string walk_origin_;
  std::uint64_t last_session_ = 0;
  std::uint64_t last_sequence_ = 0;
  std::uint64_t maps_accepted_ = 0;
  bool have_previous_ = false;
  OperatorMode previous_mode_ = OperatorMode::kDamped;
  std::uint32_t previous_faults_ = 0;

  struct AtomicStats {
    std::atomic<std::uint64_t> commands_received{0}, commands_accepted{0}, commands_refused{0},
        operator_losses{0}, telemetry_published{0}, telemetry_late{0},
        probe_reports_published{0}, probing_events_published{0}, events_published{0}, maps_received{0},
        maps_refused{0}, estops_received{0}, priority_stops{0}, priority_replies_lost{0},
        rate_limited{0}, intake_overflows{0}, superseded{0};
  } stats_;

  std::atomic<bool> running_{false};
  std::thread thread_;
  std::thread priority_thread_;
};

}  // namespace surefoot::daemon
