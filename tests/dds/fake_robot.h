#pragma once
// A stand-in for surefootd's supervisor and rt side, wired to a DdsBridge as the daemon wires
// it: it takes the bridge's validated commands in order through the CommandQueue (one per
// millisecond step, as the supervisor takes one at a time), moves through the operator modes as
// the robot would (standing up and stopping take a few tens of ms), and counts the e-stops and
// direct stops that reach its "rt" path.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/dds_bridge.h"
#include "daemon/spsc_queue.h"
#include "daemon/wait_free.h"

namespace surefoot::daemon::testing {

class FakeRobot {
 public:
  static constexpr std::chrono::milliseconds kTransition{40};

  FakeRobot() : thread_([this] { Run(); }) {}
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;
  ~FakeRobot() {
    running_ = false;
    thread_.join();
  }

  BridgeHooks Hooks() {
    BridgeHooks hooks;
    hooks.read_snapshot = [this](RobotSnapshot* out) {
      const std::lock_guard<std::mutex> lock(mutex_);
      *out = snapshot_;
    };
    hooks.request_estop = [this] {
      const std::lock_guard<std::mutex> lock(mutex_);
      Latch();
      snapshot_.estops_taken = static_cast<std::uint64_t>(estops_.fetch_add(1) + 1);
      snapshot_.estop_cycle = snapshot_.cycle + 1;
      return snapshot_.estops_taken;
    };
    hooks.request_stop = [this] {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (snapshot_.mode == OperatorMode::kWalking) {
        snapshot_.mode = OperatorMode::kStopping;
        settle_at_ = std::chrono::steady_clock::now() + kTransition;
      }
      snapshot_.stops_taken = static_cast<std::uint64_t>(stops_.fetch_add(1) + 1);
      snapshot_.stop_cycle = snapshot_.cycle + 1;
      return snapshot_.stops_taken;
    };
    hooks.rt_cycles = [this] {
      const std::lock_guard<std::mutex> lock(mutex_);
      return snapshot_.cycle;
    };
    hooks.commands = &commands_;
    hooks.next_probing_record = [this](ProbingRecordData* out) { return records_.Pop(out); };
    hooks.elevation_maps = maps_.get();
    return hooks;
  }

  OperatorMode mode() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return snapshot_.mode;
  }
  // Changes the robot's state directly (as the controller itself would).
  template <typename Fn>
  void Edit(Fn fn) {
    const std::lock_guard<std::mutex> lock(mutex_);
    fn(&snapshot_);
  }
  std::vector<ValidatedCommand> received() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  // The latest command received (a default one if none).
  ValidatedCommand last_received() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return received_.empty() ? ValidatedCommand{} : received_.back();
  }
  int estops() const { return estops_.load(); }
  int stops() const { return stops_.load(); }
  // The probing walk's side of the record hand-off: a report, or an event.
  bool Report(const ProbeReportData& report) {
    ProbingRecordData record;
    record.is_report = true;
    record.report = report;
    return records_.Push(record);
  }
  bool ReportEvent(int kind, int leg, const std::string& text) {
    ProbingRecordData record;
    record.event_kind = kind;
    record.leg = leg;
    std::copy_n(text.data(), std::min(text.size(), record.text.size() - 1), record.text.data());
    return records_.Push(record);
  }
  // The terrain side of the map hand-off: the latest map taken (count 0: none yet).
  ElevationMapInput TakeMap() {
    maps_->Fetch();
    return maps_->latest();
  }

 private:
  void Latch() {
    snapshot_.mode = OperatorMode::kFault;
    snapshot_.faults |= 1u;
    snapshot_.fault_text = "e-stop";
  }

  void Apply(const ValidatedCommand& command, std::chrono::steady_clock::time_point now) {
    OperatorMode& mode = snapshot_.mode;
    switch (command.kind) {
      case CommandKind::kStand:
        if (mode == OperatorMode::kDamped || mode == OperatorMode::kSittingDown) {
          mode = OperatorMode::kStandingUp;
          settle_at_ = now + kTransition;
        }
        break;
      case CommandKind::kDamp:
        if (mode == OperatorMode::kStanding || mode == OperatorMode::kStandingUp) {
          mode = OperatorMode::kSittingDown;
          settle_at_ = now + kTransition;
        }
        break;
      case CommandKind::kWalk:
        if (mode == OperatorMode::kStanding || mode == OperatorMode::kWalking) {
          mode = OperatorMode::kWalking;
          snapshot_.walk = command.walk;
        }
        break;
      case CommandKind::kStop:
        if (mode == OperatorMode::kWalking || mode == OperatorMode::kReturningSafe) {
          mode = OperatorMode::kStopping;
          settle_at_ = now + kTransition;
        }
        break;
      case CommandKind::kReturnSafe:
        mode = OperatorMode::kReturningSafe;
        settle_at_ = now + 2 * kTransition;
        break;
      case CommandKind::kEStop:
        Latch();
        break;
      case CommandKind::kReset:
        if (mode == OperatorMode::kFault) {
          mode = OperatorMode::kDamped;
          snapshot_.faults = 0;
          snapshot_.fault_text.clear();
        }
        break;
    }
  }

  void Run() {
    while (running_) {
      const auto now = std::chrono::steady_clock::now();
      ValidatedCommand command;
      const bool fresh = commands_.Pop(&command);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (fresh && command.stops_seen < snapshot_.stops_taken) {
          snapshot_.superseded_command_id = command.id;  // a direct stop came after it
        } else if (fresh) {
          received_.push_back(command);
          Apply(command, now);
          snapshot_.applied_command_id = command.id;
        }
        OperatorMode& mode = snapshot_.mode;
        if (now >= settle_at_) {
          if (mode == OperatorMode::kStandingUp || mode == OperatorMode::kStopping ||
              mode == OperatorMode::kReturningSafe) {
            mode = OperatorMode::kStanding;
          } else if (mode == OperatorMode::kSittingDown) {
            mode = OperatorMode::kDamped;
          }
        }
        ++snapshot_.cycle;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  mutable std::mutex mutex_;
  RobotSnapshot snapshot_;  // guarded by mutex_
  std::vector<ValidatedCommand> received_;  // guarded by mutex_
  std::chrono::steady_clock::time_point settle_at_{};
  std::atomic<int> estops_{0};
  std::atomic<int> stops_{0};
  CommandQueue commands_;
  SpscQueue<ProbingRecordData, 64> records_;
  std::unique_ptr<TripleBuffer<ElevationMapInput>> maps_ =
      std::make_unique<TripleBuffer<ElevationMapInput>>();
  std::atomic<bool> running_{true};
  std::thread thread_;  // last: starts once the rest exists
};

}  // namespace surefoot::daemon::testing
