#pragma once
/// @file
/// surefootd's DDS bridge (library surefoot::dds_bridge): one non-real-time thread, `dds`, that
///  - takes operator commands (topic surefoot_command in the robot's partition), validates each
///    (CommandValidator) against the robot's mode, answers each with a Reply, and hands an
///    accepted one on as a ValidatedCommand through a wait-free TripleBuffer (latest wins:
///    commands are intents, each validated against the mode the robot is in). An e-stop also
///    goes to `request_estop` at once (RtScheduler::RequestEStop), before the reply;
///  - watches the liveliness of the operator whose walk it accepted last: when that writer stops
///    being alive (the client exited, crashed, lost the network or froze for its lease), the
///    bridge hands on a stop of its own (ValidatedCommand::internal) and publishes
///    EVENT_OPERATOR_LOST;
///  - publishes telemetry at a configured rate from the robot's snapshot, events (mode changes,
///    faults raised and cleared, return-safe, collapses) and the supervisor's probe reports;
///  - takes elevation maps and gives each to the map intake (daemon/map_intake.h), which checks
///    it and hands it on through a MapSource; telemetry reports what the intake did.
/// Nothing from DDS reaches the real-time threads: only these plain values through wait-free
/// hand-offs (daemon/wait_free.h).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/command_validator.h"
#include "daemon/map_intake.h"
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
};

enum class ProbeOutcome : std::uint8_t { kSafe = 0, kCollapsed, kNoContact };  ///< IDL ProbeResult

/// One probe's report from the supervisor: a trivially copyable value.
struct ProbeReportData {
  static constexpr int kMaxEnvelope = 16;
  static constexpr int kMaxAlternatives = 8;

  std::uint64_t count = 0;  ///< reports made so far (1 for the first); the bridge publishes a change
  std::uint64_t stride = 0;
  int leg = 0;                       ///< 0..3
  std::array<double, 3> p_WF{};      ///< m, the foothold probed, in W
  int num_envelope = 0;              ///< [0, kMaxEnvelope]
  std::array<std::array<double, 3>, kMaxEnvelope> grf_envelope_W{};  ///< N, in W
  ProbeOutcome result = ProbeOutcome::kSafe;
  double displacement = 0.0;         ///< m, largest foot displacement while probing
  int num_alternatives = 0;          ///< [0, kMaxAlternatives]
  std::array<std::array<double, 3>, kMaxAlternatives> alternatives_W{};  ///< m, in W
};

/// How the bridge reaches the rest of the daemon (the daemon wires these; tests wire fakes).
/// The buffers must outlive the bridge.
struct BridgeHooks {
  /// Bridge thread: the robot's latest state (e.g. from RtScheduler::ReadState and the
  /// supervisor's state). Required.
  std::function<void(RobotSnapshot*)> read_snapshot;
  /// Bridge thread, for an accepted e-stop, before the reply: must reach the rt thread at once
  /// (RtScheduler::RequestEStop). Required.
  std::function<void()> request_estop;
  /// Validated commands; the bridge is the writer, the supervisor the reader. Required.
  TripleBuffer<ValidatedCommand>* commands = nullptr;
  /// Probe reports; the supervisor writes, the bridge reads. Null: none are published.
  TripleBuffer<ProbeReportData>* probe_reports = nullptr;
  /// Takes the elevation maps (on the bridge thread). Null: maps are not subscribed.
  MapIntake* map_intake = nullptr;
  /// Where the controller's maps come from (DDS or the simulator), for Telemetry.maps.published.
  /// May be null.
  const MapSource* map_source = nullptr;
};

/// The bridge's settings: a value.
struct BridgeConfig {
  std::string robot = "aliengo";     ///< the DDS partition (see dds::ValidateRobotName)
  int domain = -1;                   ///< DDS domain id; -1: the configured default
  double telemetry_rate_hz = 50.0;   ///< (0, 1000]
  /// The longest liveliness lease the command reader accepts from an operator, (0, 10 s].
  std::chrono::nanoseconds max_operator_lease = std::chrono::seconds(1);
  CommandLimits limits;
  bool log = true;                   ///< one stderr line per command and per operator loss
};

/// Throws std::invalid_argument naming the field ("dds.telemetry_rate_hz"), the value and the
/// allowed range (and as ValidateCommandLimits, dds::ValidateRobotName).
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
  std::uint64_t probe_reports_lost = 0;    ///< overwritten before the bridge saw them
  std::uint64_t events_published = 0;
  std::uint64_t maps_received = 0;
  std::uint64_t maps_refused = 0;
};

/// The bridge: an identity (non-copyable). Construction creates its DDS participant and
/// endpoints; Start runs the `dds` thread; Stop (or destruction) ends it.
class DdsBridge {
 public:
  /// Throws std::invalid_argument (ValidateBridgeConfig, a missing required hook) or
  /// dds::DdsError (participant or endpoints refused, e.g. by the security plugins).
  DdsBridge(const BridgeConfig& config, BridgeHooks hooks);
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;
  ~DdsBridge();

  /// Starts the thread (once).
  void Start();
  /// Ends the thread after its current step and joins it. Idempotent.
  void Stop();

  BridgeStats stats() const;

 private:
  struct Endpoints;
  struct LivelinessChange {
    std::int64_t writer;  // dds_instance_handle_t of the writer
    int alive_change;
  };

  void Run();
  std::vector<LivelinessChange> TakeLivelinessChanges();
  void HandleCommands();
  void HandleLiveliness(const std::vector<LivelinessChange>& changes);
  void HandleMaps();
  void Tick();
  void PublishEvent(int kind, int leg, const std::string& text);
  std::uint64_t HandOn(ValidatedCommand command);  // returns the id given

  BridgeConfig config_;
  BridgeHooks hooks_;
  CommandValidator validator_;
  RobotSnapshot snapshot_;

  std::mutex liveliness_mutex_;
  std::vector<LivelinessChange> liveliness_changes_;  // guarded by liveliness_mutex_
  std::unique_ptr<Endpoints> endpoints_;

  // Bridge thread only.
  std::uint64_t handed_off_ = 0;
  std::int64_t walk_owner_ = 0;      // writer of the last accepted walk; 0: none
  std::uint64_t walk_session_ = 0;
  std::string walk_origin_;
  std::uint64_t last_session_ = 0;
  std::uint64_t last_sequence_ = 0;
  std::uint64_t probe_reports_seen_ = 0;
  bool have_previous_ = false;
  OperatorMode previous_mode_ = OperatorMode::kDamped;
  std::uint32_t previous_faults_ = 0;

  struct AtomicStats {
    std::atomic<std::uint64_t> commands_received{0}, commands_accepted{0}, commands_refused{0},
        operator_losses{0}, telemetry_published{0}, telemetry_late{0},
        probe_reports_published{0}, probe_reports_lost{0}, events_published{0}, maps_received{0},
        maps_refused{0};
  } stats_;

  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace surefoot::daemon
