#pragma once
/// @file
/// The vocabulary of the probing walk (paper Sec. II-D, Fig. 4): the phases of each leg's state
/// machine, the verdict of a probe, what one probe reports and the events the machine emits. Plain
/// values; every type is trivially copyable, so that they cross the threads' wait-free hand-offs
/// and the shared-memory segment as they are.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include <Eigen/Core>

namespace surefoot::probing {

using Vector3 = Eigen::Vector3d;
inline constexpr int kNumLegs = 4;
inline constexpr int kNumEnvelopeForces = 6;

/// The states of the paper's Fig. 4, plus kStance for a leg that is not the probing one. The
/// numeric codes are part of the interfaces (telemetry columns ctl_phase_*, the shared-memory
/// segment, DDS): never renumber.
enum class LegPhase : std::uint8_t {
  kStance = 0,         ///< not probing: stands on its latest safe foothold
  kPreOpt = 1,         ///< target pose and reference footholds
  kSend = 2,           ///< (VFA and) the stride TO's request
  kOpt = 3,            ///< waiting for the TO; the robot holds its stance
  kMove = 4,           ///< base into the other legs' support polygon, then the swing starts
  kDetectContact = 5,  ///< swinging / descending until contact or over-extension
  kProbe = 6,          ///< pressing the GRF envelope on the foothold
  kProbeAround = 7,    ///< the same at the points around it, then back onto it
  kLegUp = 8,          ///< collapse (or no contact): foot held up below the hip
  kReturnSafe = 9,     ///< back onto the latest safe foothold; then the walk stops
};
inline constexpr int kNumLegPhases = 10;
std::string_view ToString(LegPhase phase);

/// Outcome of one probe.
enum class ProbeVerdict : std::uint8_t {
  kSafe = 0,       ///< the foothold held every envelope force
  kCollapsed = 1,  ///< the foot moved more than the collapse threshold while pressing
  kNoContact = 2,  ///< no contact before the leg's maximum extension
};
std::string_view ToString(ProbeVerdict verdict);

/// One probe of one point: a value. Forces are contact forces on the robot in W (N), positions
/// in W (m), times on the controller's clock (s).
struct ProbeReport {
  double t_s = 0.0;          ///< when the verdict was reached
  int leg = -1;              ///< 0..3 (FR, FL, RR, RL)
  std::uint64_t stride = 0;  ///< strides (four leg turns) completed before this probe
  int attempt = 0;           ///< 0: the TO's foothold; k: the k-th alternative
  int point = 0;             ///< 0: the foothold itself; k: the k-th probe-around point
  Vector3 p_target_WF = Vector3::Zero();  ///< where the foot was sent
  Vector3 p_WF = Vector3::Zero();  ///< where it made contact (the target when it made none)
  std::array<Vector3, kNumEnvelopeForces> envelope_W{};  ///< in the order pressed
  /// Estimated foot force of each hold, averaged over its second half (NaN for holds not reached).
  std::array<Vector3, kNumEnvelopeForces> applied_W{};
  int forces_applied = 0;    ///< holds completed
  double displacement_m = 0.0;  ///< largest foot displacement from the contact while pressing
  ProbeVerdict verdict = ProbeVerdict::kSafe;
};

/// What the machine tells the operator and the logs. A value.
enum class EventKind : std::uint8_t {
  kPhaseChanged = 0,   ///< a leg changed phase (leg, from, to)
  kCollapseDetected,   ///< the probing foothold gave way (leg)
  kStanceCollapse,     ///< a stance foothold gave way while another leg probed (leg)
  kReturnSafe,         ///< the leg returns to its latest safe foothold (leg)
  kWalkStopped,        ///< the walk ended (text says why)
  kPlanningFailed,     ///< the stride TO failed or took too long
};
std::string_view ToString(EventKind kind);

/// Why a probing walk ended.
enum class StopReason : std::uint8_t {
  kNone = 0,
  kOperatorStop,      ///< stop (or the operator's liveliness lost)
  kOperatorReturnSafe,
  kAlternativesExhausted,  ///< every alternative of a leg failed: RETURN_SAFE
  kPlanningFailed,
  kStanceCollapse,
  kNoSupport,         ///< the base could not reach the support polygon
  kAborted,           ///< ended from outside (the rt loop left walking: e-stop, fault, late MPC)
  /// RETURN_SAFE's foot found no ground at the latest safe foothold: held up on three legs
  /// (ProbingMachine::stranded). Last, so that the codes before it keep their values.
  kSafeFootholdGone,
};
std::string_view ToString(StopReason reason);

struct Event {
  double t_s = 0.0;
  EventKind kind = EventKind::kPhaseChanged;
  int leg = -1;
  LegPhase from = LegPhase::kStance;
  LegPhase to = LegPhase::kStance;
  StopReason reason = StopReason::kNone;
};

/// The machine's state as telemetry shows it: a value.
struct ProbingStatus {
  bool active = false;  ///< a probing walk runs
  std::array<LegPhase, kNumLegs> phase{};
  int probing_leg = -1;
  std::uint64_t strides = 0;
  std::uint64_t probes = 0;
  std::uint64_t collapses = 0;
  /// The envelope force pressed now (NaN when none), and the current envelope's componentwise
  /// bounds (NaN before the first), N, on the robot, in W.
  Vector3 f_probe_W = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 envelope_min_W = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 envelope_max_W = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  /// What each foot's current foothold is trusted with: the largest normal force it held when
  /// it was probed, N (+infinity: a foothold the walk started on). The trusted-load limit of
  /// probing.trusted_load_factor is this times the factor.
  std::array<double, kNumLegs> trusted_load_n{
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  StopReason stop_reason = StopReason::kNone;
};

}  // namespace surefoot::probing
