#include "daemon/bridge_wiring.h"

#include <algorithm>
#include <limits>
#include <string>

#include "daemon/sequencer.h"
#include "idl/dds_topics.h"

namespace surefoot::daemon {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kLegNames[4] = {"FR", "FL", "RR", "RL"};

BridgeLoopTiming TimingOf(const LoopTiming& timing) {
  BridgeLoopTiming out;
  out.period = timing.period;
  out.cycles = timing.cycles;
  out.deadline_misses = timing.deadline_misses;
  out.cycle_time_p50 = timing.cycle_time.p50;
  out.cycle_time_p99 = timing.cycle_time.p99;
  out.cycle_time_max = timing.cycle_time.max;
  return out;
}

}  // namespace

void FillSnapshot(const DaemonState& state, const LoopTiming& mpc,
                  std::uint64_t applied_command_id, RobotSnapshot* out) {
  FillSnapshot(state, mpc, applied_command_id, 0, out);
}

void FillSnapshot(const DaemonState& state, const LoopTiming& mpc,
                  std::uint64_t applied_command_id, std::uint64_t superseded_command_id,
                  RobotSnapshot* out) {
  out->time = state.time;
  out->cycle = state.cycle;
  out->mode = OperatorModeOf(state);
  // The estimate while the WBC runs (balancing, walking); NaN where there is none.
  const EstimateSnapshot& estimate = state.estimate;
  out->p_WB = estimate.valid ? estimate.p_WB : std::array<double, 3>{kNaN, kNaN, kNaN};
  out->v_WB = estimate.valid ? estimate.v_WB : std::array<double, 3>{kNaN, kNaN, kNaN};
  out->quat_WB = estimate.valid ? estimate.quaternion_WB : state.measured.imu.quaternion_WB;
  out->w_B = state.measured.imu.gyro_B;
  for (std::size_t j = 0; j < out->q.size(); ++j) {
    out->q[j] = state.measured.joints[j].position;
    out->qd[j] = state.measured.joints[j].velocity;
    out->tau[j] = state.measured.joints[j].torque;
  }
  for (std::size_t leg = 0; leg < out->f_W.size(); ++leg) {
    out->f_W[leg] = estimate.valid ? estimate.f_WF[leg] : std::array<double, 3>{kNaN, kNaN, kNaN};
  }
  out->contact = estimate.valid ? estimate.in_contact : std::array<bool, 4>{};
  out->external_force_W =
      estimate.valid ? estimate.external_force_W : std::array<double, 3>{kNaN, kNaN, kNaN};
  out->external_torque_W =
      estimate.valid ? estimate.external_torque_W : std::array<double, 3>{kNaN, kNaN, kNaN};
  if (state.mode == ControlMode::kWalking) {
    out->walk.probe = state.walk.probe;
    out->walk.use_map = state.walk.use_map;
    out->walk.speed = state.walk.speed;
    out->walk.direction_B = state.walk.direction_B;
  }
  out->wbc = TimingOf(state.timing);
  out->mpc = TimingOf(mpc);
  out->faults = state.safety.faults;
  out->fault_text = state.safety.faults == 0 ? "" : DescribeFaults(state.safety.faults);
  out->applied_command_id = applied_command_id;
  out->superseded_command_id = superseded_command_id;
  out->estops_taken = state.estops_taken;
  out->estop_cycle = state.estop_cycle;
  out->stops_taken = state.stops_taken;
  out->stop_cycle = state.stop_cycle;
}

void ToRecordData(const ProbingRecord& record, ProbingRecordData* out) {
  *out = ProbingRecordData{};
  out->is_report = record.is_report;
  auto copy = [](const Eigen::Vector3d& v, std::array<double, 3>* to) { *to = {v.x(), v.y(), v.z()}; };
  if (record.is_report) {
    const probing::ProbeReport& r = record.report;
    ProbeReportData& d = out->report;
    d.stride = r.stride;
    d.leg = r.leg;
    d.attempt = r.attempt;
    d.point = r.point;
    copy(r.p_WF, &d.p_WF);
    copy(r.p_target_WF, &d.target_W);
    d.num_envelope = probing::kNumEnvelopeForces;
    for (int i = 0; i < probing::kNumEnvelopeForces; ++i) {
      copy(r.envelope_W[static_cast<std::size_t>(i)], &d.grf_envelope_W[static_cast<std::size_t>(i)]);
    }
    d.num_applied = r.forces_applied;
    for (int i = 0; i < r.forces_applied; ++i) {
      copy(r.applied_W[static_cast<std::size_t>(i)], &d.applied_W[static_cast<std::size_t>(i)]);
    }
    d.result = static_cast<ProbeOutcome>(r.verdict);  // the same codes (probing_types.h, IDL)
    d.displacement = r.displacement_m;
    return;
  }
  const probing::Event& e = record.event;
  out->leg = e.leg;
  const char* leg = e.leg >= 0 && e.leg < 4 ? kLegNames[e.leg] : "-";
  std::string text;
  switch (e.kind) {
    case probing::EventKind::kPhaseChanged:
      out->event_kind = surefoot_EVENT_PROBE_PHASE;
      text = std::string("leg ") + leg + ": " + std::string(probing::ToString(e.from)) + " -> " +
             std::string(probing::ToString(e.to));
      break;
    case probing::EventKind::kCollapseDetected:
      out->event_kind = surefoot_EVENT_COLLAPSE_DETECTED;
      text = std::string("leg ") + leg + ": the foothold collapsed while probing; the foot lifts";
      break;
    case probing::EventKind::kStanceCollapse:
      out->event_kind = surefoot_EVENT_STANCE_COLLAPSE;
      text = std::string("leg ") + leg + ": its foothold gave way while another leg probed";
      break;
    case probing::EventKind::kReturnSafe:
      out->event_kind = surefoot_EVENT_RETURN_SAFE;
      text = std::string("leg ") + leg + ": back to its latest safe foothold (" +
             std::string(probing::ToString(e.reason)) + ")";
      break;
    case probing::EventKind::kWalkStopped:
      out->event_kind = surefoot_EVENT_WALK_STOPPED;
      text = std::string("the probing walk stopped: ") + std::string(probing::ToString(e.reason));
      break;
    case probing::EventKind::kPlanningFailed:
      out->event_kind = surefoot_EVENT_PLANNING_FAILED;
      text = std::string("leg ") + leg + ": the stride TO failed or took too long";
      break;
  }
  const std::size_t n = std::min(text.size(), out->text.size() - 1);
  std::copy_n(text.data(), n, out->text.data());
  out->text[n] = '\0';
}

BridgeHooks DaemonBridgeHooks(Daemon& daemon, CommandQueue* commands) {
  BridgeHooks hooks;
  hooks.read_snapshot = [&daemon](RobotSnapshot* out) {
    // The outcomes first: the state read after them already shows those commands taken.
    const std::uint64_t applied = daemon.applied_command_id();
    const std::uint64_t superseded = daemon.superseded_command_id();
    DaemonState state;
    daemon.scheduler().ReadState(&state);
    FillSnapshot(state, daemon.scheduler().ReadMpcTiming(), applied, superseded, out);
  };
  // These three run on Cyclone's thread from the bridge's construction on, maybe before the
  // daemon started: Daemon's own calls, valid then too.
  hooks.request_estop = [&daemon] { return daemon.RequestEStop(); };
  hooks.request_stop = [&daemon] { return daemon.RequestStop(); };
  hooks.rt_cycles = [&daemon] { return daemon.rt_cycles(); };
  hooks.commands = commands;
  hooks.next_probing_record = [&daemon](ProbingRecordData* out) {
    ProbingRecord record;
    if (!daemon.locomotion().records().Pop(&record)) return false;
    ToRecordData(record, out);
    return true;
  };
  return hooks;
}

}  // namespace surefoot::daemon
