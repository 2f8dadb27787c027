#pragma once
/// @file
/// The mpc loop's work (docs/architecture.md, "mpc" thread, 100 Hz): from the rt loop's latest
/// DaemonState, the crawl walker (mpc::CrawlWalker: the crawl plan, stride after stride, and one
/// real-time SQP iteration per call) and the hand-off of its solution to the rt loop, where the
/// WBC tracks it (RtCycle in ControlMode::kWalking).
///
/// The walker runs only while the rt loop walks. A walk request (WalkState::request changing)
/// starts or turns the crawl from the current estimate; WalkState::stopping finishes the swing in
/// progress and plans a stand. Each Step's solution carries a sequence number, so the rt loop can
/// tell a solution of the current walk from one left over from an earlier one.

#include <atomic>
#include <cstdint>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/components.h"
#include "daemon/daemon_state.h"
#include "daemon/wait_free.h"
#include "estimation/estimator.h"
#include "model/robot_model.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/walk/crawl_walker.h"

namespace surefoot::daemon {

/// The estimate of a DaemonState as the estimator's type (base pose and twist from the snapshot,
/// joints from the measurement): what the MPC's initial state is computed from. Real-time safe.
void EstimateOf(const DaemonState& state, estimation::EstimatedState* out);

/// An identity (non-copyable). Step and Publish run on the mpc thread (or in lock-step);
/// FetchSolution on the rt thread. After construction nothing allocates, locks or throws.
class Locomotion final : public PlanningComponent {
 public:
  /// Builds the centroidal model of `model` at the nominal stance of `robot` and the walker from
  /// the mpc and gait sections of `controller` (allocates). Throws std::invalid_argument naming
  /// the field for an invalid configuration.
  Locomotion(const model::RobotModel& model, const config::RobotConfig& robot,
             const config::ControllerConfig& controller);

  /// One mpc cycle on the rt loop's latest `state` (see the file comment). Does nothing while the
  /// rt loop does not walk or has no valid estimate.
  void Step(const DaemonState& state) override;
  /// Makes the solution of the last Step (if it made one) the rt loop's latest.
  void Publish() override;

  /// rt thread: the newest published solution, or nullptr before the first.
  const mpc::MpcSolution* FetchSolution() noexcept;
  /// rt thread: WalkState::walk of the state the fetched solution was planned from (0: none).
  std::uint64_t fetched_walk() const noexcept { return solutions_.latest().walk; }

  /// Whether a probing component is attached (the probing walk and return-safe need one). None
  /// is yet: the daemon refuses those commands as unavailable because of this.
  bool probing_available() const noexcept { return false; }

  const mpc::CentroidalModel& centroidal_model() const { return centroidal_; }
  /// Any thread: Steps that ran the walker, and those whose SQP status was not usable.
  std::uint64_t solves() const noexcept { return solves_.load(std::memory_order_relaxed); }
  std::uint64_t failures() const noexcept { return failures_.load(std::memory_order_relaxed); }

 private:
  mpc::CentroidalModel centroidal_;
  mpc::CrawlWalker walker_;
  // A solution with the walk it belongs to (WalkState::walk of the state it was planned from).
  struct WalkSolution {
    mpc::MpcSolution solution;
    std::uint64_t walk = 0;
  };
  TripleBuffer<WalkSolution> solutions_;
  estimation::EstimatedState estimate_;  // mpc thread's scratch
  std::uint64_t seen_request_ = 0;
  bool stop_sent_ = false;
  bool fresh_ = false;  // Step made a solution that Publish has not published yet
  std::uint64_t sequence_ = 0;
  std::atomic<std::uint64_t> solves_{0};
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace surefoot::daemon
