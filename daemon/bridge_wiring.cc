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
  out->time = state.time;
  out->cycle = state.cycle;
  out->mode = OperatorModeOf(state);
  out->p_WB = {kNaN, kNaN, kNaN};
  out->v_WB = {kNaN, kNaN, kNaN};
  out->quat_WB = state.measured.imu.quaternion_WB;
  out->w_B = state.measured.imu.gyro_B;
  for (std::size_t j = 0; j < out->q.size(); ++j) {
    out->q[j] = state.measured.joints[j].position;
    out->qd[j] = state.measured.joints[j].velocity;
    out->tau[j] = state.measured.joints[j].torque;
  }
  for (auto& f : out->f_W) f = {kNaN, kNaN, kNaN};
  out->contact = {};
  out->external_force_W = {kNaN, kNaN, kNaN};
  out->external_torque_W = {kNaN, kNaN, kNaN};
  out->wbc = TimingOf(state.timing);
  out->mpc = TimingOf(mpc);
  out->faults = state.safety.faults;
  out->fault_text = state.safety.faults == 0 ? "" : DescribeFaults(state.safety.faults);
  out->applied_command_id = applied_command_id;
}

BridgeHooks DaemonBridgeHooks(Daemon& daemon, TripleBuffer<ValidatedCommand>* commands) {
  BridgeHooks hooks;
  hooks.read_snapshot = [&daemon](RobotSnapshot* out) {
    // The applied id first: the state read after it already shows that command taken.
    const std::uint64_t applied = daemon.applied_command_id();
    DaemonState state;
    daemon.scheduler().ReadState(&state);
    FillSnapshot(state, daemon.scheduler().ReadMpcTiming(), applied, out);
  };
  hooks.request_estop = [&daemon] { daemon.scheduler().RequestEStop(); };
  hooks.commands = commands;
  return hooks;
}

}  // namespace surefoot::daemon
