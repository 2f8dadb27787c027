#include "daemon/bridge_wiring.h"

#include <limits>

#include "daemon/sequencer.h"

namespace surefoot::daemon {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  return hooks;
}

}  // namespace surefoot::daemon
