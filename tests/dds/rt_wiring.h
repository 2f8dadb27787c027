#pragma once
// The DDS bridge wired to the daemon's real rt side (RtScheduler, RtCycle, on the daemon tests'
// FakeHardware), as surefootd is to wire it: a supervisor component that turns the bridge's
// validated commands into the rt loop's OperatorIntent, the e-stop straight to
// RtScheduler::RequestEStop, and the robot snapshot from the rt loop's DaemonState. Walking
// needs the probing state machine, which the daemon does not have yet: walk, stop and
// return-safe are taken (their id is applied) but move nothing.

#include <atomic>
#include <chrono>
#include <memory>

#include "daemon/dds_bridge.h"
#include "daemon/rt_cycle.h"
#include "daemon/rt_scheduler.h"
#include "daemon/safety_supervisor.h"
#include "daemon/sequencer.h"
#include "tests/daemon/fake_hardware.h"

namespace surefoot::daemon::testing {

class BridgeSupervisor final : public SupervisorComponent {
 public:
  explicit BridgeSupervisor(CommandQueue* commands) : commands_(commands) {}

  void Step(const DaemonState& /*state*/, OperatorIntent* intent) override {
    ValidatedCommand command;
    if (!commands_->Pop(&command)) return;
    auto issue = [intent](Request request) {
      ++intent->sequence;
      intent->request = request;
    };
    switch (command.kind) {
      case CommandKind::kStand: issue(Request::kStand); break;
      case CommandKind::kDamp: issue(Request::kSitDown); break;
      case CommandKind::kReset: ++intent->resets; break;
      case CommandKind::kEStop:  // already latched through RequestEStop
      case CommandKind::kWalk:
      case CommandKind::kStop:
      case CommandKind::kReturnSafe: break;
    }
    applied_.store(command.id);
  }

  std::uint64_t applied() const { return applied_.load(); }

 private:
  CommandQueue* commands_;
  std::atomic<std::uint64_t> applied_{0};
};

inline void FillSnapshot(const DaemonState& state, std::uint64_t applied, RobotSnapshot* out) {
  out->time = state.time;
  out->cycle = state.cycle;
  out->mode = OperatorModeOf(state);
  for (std::size_t j = 0; j < out->q.size(); ++j) {
    out->q[j] = state.measured.joints[j].position;
    out->qd[j] = state.measured.joints[j].velocity;
    out->tau[j] = state.measured.joints[j].torque;
  }
  out->quat_WB = state.measured.imu.quaternion_WB;
  out->wbc.period = state.timing.period;
  out->wbc.cycles = state.timing.cycles;
  out->wbc.deadline_misses = state.timing.deadline_misses;
  out->wbc.cycle_time_p50 = state.timing.cycle_time.p50;
  out->wbc.cycle_time_p99 = state.timing.cycle_time.p99;
  out->wbc.cycle_time_max = state.timing.cycle_time.max;
  out->faults = state.safety.faults;
  out->fault_text = state.safety.faults == 0 ? "" : DescribeFaults(state.safety.faults);
  out->applied_command_id = applied;
  out->estops_taken = state.estops_taken;
  out->estop_cycle = state.estop_cycle;
  out->stops_taken = state.stops_taken;
  out->stop_cycle = state.stop_cycle;
}

// The rt side running on FakeHardware, with the hooks the bridge takes.
class RtRig {
 public:
  explicit RtRig(std::chrono::nanoseconds supervisor_period = std::chrono::milliseconds(20))
      : hardware_(LyingPose()),
        cycle_(TestRobotConfig(), TestControllerConfig(), TestDaemonConfig()),
        supervisor_(&commands_) {
    hardware_.Init();
    hardware_.Configure();
    hardware_.Activate();
    const SchedulerPeriods periods{std::chrono::milliseconds(4), std::chrono::milliseconds(10),
                                   supervisor_period};
    scheduler_ = std::make_unique<RtScheduler>(hardware_, cycle_, TestDaemonConfig(), periods,
                                               nullptr, &supervisor_, nullptr);
    scheduler_->Start();
  }
  RtRig(const RtRig&) = delete;
  RtRig& operator=(const RtRig&) = delete;
  ~RtRig() {
    scheduler_->Stop();
    hardware_.Deactivate();
  }

  BridgeHooks Hooks() {
    BridgeHooks hooks;
    hooks.read_snapshot = [this](RobotSnapshot* out) {
      DaemonState state;
      scheduler_->ReadState(&state);
      FillSnapshot(state, supervisor_.applied(), out);
    };
    hooks.request_estop = [this] { return scheduler_->RequestEStop(); };
    hooks.request_stop = [this] { return scheduler_->RequestStop(); };
    hooks.rt_cycles = [this] { return scheduler_->cycles(); };
    hooks.commands = &commands_;
    return hooks;
  }

  DaemonState State() const {
    DaemonState state;
    scheduler_->ReadState(&state);
    return state;
  }

 private:
  FakeHardware hardware_;
  RtCycle cycle_;
  CommandQueue commands_;
  BridgeSupervisor supervisor_;
  std::unique_ptr<RtScheduler> scheduler_;
};

}  // namespace surefoot::daemon::testing
