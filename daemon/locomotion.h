#pragma once
/// @file
/// The mpc loop's work (docs/architecture.md, "mpc" thread, 100 Hz): from the rt loop's latest
/// DaemonState, one of two walkers, and the hand-off of its solution to the rt loop, where the WBC
/// tracks it (RtCycle in ControlMode::kWalking):
///   - mpc::CrawlWalker, the MPC-only crawl (the paper's baseline: WalkState::probe false);
///   - probing::ProbingWalker, the stepping-probing walk (WalkState::probe true): the state
///     machine, its motions in the MPC, and its stride TO requests, which StridePlanning carries to
///     the planner thread (StridePlannerComponent) and whose responses come back the same way.
///
/// A walk request (WalkState::request changing) starts or turns the walk from the current
/// estimate; WalkState::stopping and WalkState::return_safe end it (the crawl after the swing in
/// progress; the probing walk once its foot is back on a safe foothold). Each Step's solution
/// carries a sequence number, so the rt loop can tell a solution of the current walk from one
/// left over from an earlier one. The probing walk's reports and events go to a ring that one
/// consumer (the DDS bridge, or the simulator's metrics) drains.

#include <atomic>
#include <cstdint>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/components.h"
#include "daemon/daemon_state.h"
#include "daemon/spsc_queue.h"
#include "daemon/wait_free.h"
#include "estimation/estimator.h"
#include "model/robot_model.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/walk/crawl_walker.h"
#include "probing/probing_walker.h"
#include "probing/stride_planner.h"

namespace surefoot::daemon {

/// The estimate of a DaemonState as the estimator's type (base pose and twist from the snapshot,
/// joints from the measurement): what the MPC's initial state is computed from. Real-time safe.
void EstimateOf(const DaemonState& state, estimation::EstimatedState* out);

/// One item of the probing walk's record: a probe's report or an event. A value.
struct ProbingRecord {
  bool is_report = false;
  probing::ProbeReport report;  ///< when is_report
  probing::Event event;         ///< otherwise
};
using ProbingRecordRing = SpscQueue<ProbingRecord, 256>;

/// The stride TO's two hand-offs between the mpc thread (requests out, responses in) and the
/// planner thread. Both wait-free triple buffers: the newest request wins.
struct StridePlanning {
  TripleBuffer<probing::StrideRequest> requests;    ///< mpc thread writes, planner reads
  TripleBuffer<probing::StrideResponse> responses;  ///< planner writes, mpc thread reads
};

/// An identity (non-copyable). Step and Publish run on the mpc thread (or in lock-step);
/// FetchSolution and FetchProbingStatus on the rt thread. After construction nothing allocates,
/// locks or throws.
class Locomotion final : public PlanningComponent {
 public:
  /// Builds the centroidal model of `model` at the nominal stance of `robot` and both walkers from
  /// `controller` (allocates). Throws std::invalid_argument naming the field for an invalid
  /// configuration.
  Locomotion(const model::RobotModel& model, const config::RobotConfig& robot,
             const config::ControllerConfig& controller);

  /// One mpc cycle on the rt loop's latest `state` (see the file comment). Does nothing while the
  /// rt loop does not walk or has no valid estimate.
  void Step(const DaemonState& state) override;
  /// Makes the solution (and the probing status) of the last Step the rt loop's latest.
  void Publish() override;

  /// rt thread: the newest published solution, or nullptr before the first.
  const mpc::MpcSolution* FetchSolution() noexcept;
  /// rt thread: WalkState::walk of the state the fetched solution was planned from (0: none).
  std::uint64_t fetched_walk() const noexcept { return solutions_.latest().walk; }
  /// rt thread: the probing machine's status published with the newest solution.
  const probing::ProbingStatus& FetchProbingStatus() noexcept;

  /// Whether the probing walk (and return-safe) can run: always, the ProbingWalker is built in.
  bool probing_available() const noexcept { return true; }

  const mpc::CentroidalModel& centroidal_model() const { return centroidal_; }
  StridePlanning& stride_planning() { return planning_; }
  /// The probing walk's reports and events (one consumer), and those refused because it was full.
  ProbingRecordRing& records() { return records_; }
  std::uint64_t records_dropped() const noexcept {
    return records_dropped_.load(std::memory_order_relaxed);
  }
  const probing::ProbingWalker& probing_walker() const { return prober_; }
  /// Any thread: Steps that ran a walker, and those whose SQP status was not usable.
  std::uint64_t solves() const noexcept { return solves_.load(std::memory_order_relaxed); }
  std::uint64_t failures() const noexcept { return failures_.load(std::memory_order_relaxed); }

 private:
  void StepProbing(const DaemonState& state, const mpc::StateVector& x0, double t);
  void CountSolve(mpc::SqpStatus status);
  /// Puts `solution` (with its status and the next sequence number) in the hand-off slot.
  void HandOff(const DaemonState& state, const mpc::MpcSolution& solution, mpc::SqpStatus status);

  mpc::CentroidalModel centroidal_;
  mpc::CrawlWalker walker_;
  probing::ProbingWalker prober_;
  // A solution with the walk it belongs to (WalkState::walk of the state it was planned from).
  struct WalkSolution {
    mpc::MpcSolution solution;
    std::uint64_t walk = 0;
  };
  TripleBuffer<WalkSolution> solutions_;
  TripleBuffer<probing::ProbingStatus> status_;
  StridePlanning planning_;
  ProbingRecordRing records_;
  estimation::EstimatedState estimate_;  // mpc thread's scratch
  probing::ProbingStatus pending_status_;
  std::uint64_t seen_request_ = 0;
  std::uint64_t sent_stride_request_ = 0;
  std::uint64_t seen_walk_ = 0;  // WalkState::walk the probing machine was started for
  bool stop_sent_ = false;
  bool return_safe_sent_ = false;
  bool probing_ = false;  // the walk in progress is the probing walk
  bool fresh_ = false;    // Step made a solution that Publish has not published yet
  std::uint64_t sequence_ = 0;
  std::atomic<std::uint64_t> records_dropped_{0};
  std::atomic<std::uint64_t> solves_{0};
  std::atomic<std::uint64_t> failures_{0};
};

/// The planner thread's work: the stride TO (probing::StridePlanner) on the newest request of a
/// Locomotion's StridePlanning. An identity; not real-time (Ipopt allocates).
class StridePlannerComponent final : public BackgroundComponent {
 public:
  /// Throws std::invalid_argument naming the field for a bad configuration.
  StridePlannerComponent(StridePlanning& planning, const mpc::CentroidalModel& model,
                         const config::ControllerConfig& controller);
  bool RunPending() override;
  void Publish() override;
  double last_job_s() const override { return last_job_s_; }
  /// CPU time and Ipopt iterations of the last job.
  double last_job_cpu_s() const { return last_job_cpu_s_; }
  int last_job_iterations() const { return last_job_iterations_; }
  /// Jobs run so far.
  std::uint64_t jobs() const noexcept { return jobs_.load(std::memory_order_relaxed); }

 private:
  StridePlanning& planning_;
  probing::StridePlanner planner_;
  std::uint64_t solved_ = 0;  // id of the last request solved
  bool fresh_ = false;
  double last_job_s_ = 0.0;
  double last_job_cpu_s_ = 0.0;
  int last_job_iterations_ = 0;
  std::atomic<std::uint64_t> jobs_{0};
};

}  // namespace surefoot::daemon
