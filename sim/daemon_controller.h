#pragma once
/// @file
/// The daemon's controller assembly as a lock-step sim::Controller (library surefoot::sim_daemon,
/// which bridges sim/ and daemon/; the sim library itself knows no daemon): RtCycle (safety
/// supervisor, staged stand-up with gravity feed-forward, sit-down, damping) with the daemon's
/// Sequencer on the supervisor slot, Locomotion (the crawl MPC and the probing walk) on the
/// planning slot and the stride TO (StridePlannerComponent) on the background slot, run by
/// daemon::LockStepScheduler in simulated time, so that a headless run uses the same components
/// as surefootd. Each MPC solution takes effect one mpc period after the state it was solved on;
/// each stride TO after kStrideToLatency (a fixed bound on its solve time, so that runs repeat
/// bit for bit; the measured solve times and any solve that took longer are in metrics.json).
///
/// Telemetry: the controller's view of the probing walk in columns ctl_* (see
/// TelemetryColumnNames); metrics.json: a "probing" object with the probes and what they found.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/locomotion.h"
#include "daemon/lockstep_scheduler.h"
#include "daemon/map_source.h"
#include "daemon/rt_cycle.h"
#include "daemon/sequencer.h"
#include "model/robot_model.h"
#include "probing/probing_types.h"
#include "sim/controller.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "terrain/vfa.h"

namespace surefoot::sim {

/// The walk that the daemon controller commands for `variant` (its probe and use_map flags; the
/// direction is the scenario's): the one place that maps `surefoot-sim run --variant` (resolved
/// by ResolveWalkVariant) to the daemon's walk. probe-map is the probing walk with use_map: the
/// runner feeds it the elevation map (ObserveElevationMap) and the planner thread's VFA adapts
/// its footholds on it. Throws VariantUnavailable ("unavailable: ...") for a variant this build
/// cannot run (none today).
daemon::WalkRequest WalkRequestOf(WalkVariant variant);

/// An identity (non-copyable).
class DaemonController final : public Controller {
 public:
  /// Computes the stance and sit-pose feed-forward from `model` (gravity `gravity_mps2`). Throws
  /// std::invalid_argument as daemon::RtCycle does for an invalid configuration.
  /// `walk`: the operator's walk to command (a scenario's `walk`), none if empty; `probe_allowed`
  /// false makes it the MPC-only baseline whatever walk->probe says.
  DaemonController(const model::RobotModel& model, const config::RobotConfig& robot,
                   const config::ControllerConfig& controller, double gravity_mps2,
                   const daemon::DaemonConfig& daemon = {},
                   std::optional<ScenarioWalk> walk = std::nullopt, bool probe_allowed = true);

  /// The stride TO's latency in simulated time: an upper bound of its solve time on the
  /// development machine (median about 0.05 s, see bench/bench_probing.cc), as the paper's 0.1 s.
  static constexpr std::chrono::nanoseconds kStrideToLatency = std::chrono::milliseconds(200);

  /// Starts a fresh controller (damping, then the stand-up the Sequencer asks for at once).
  void Reset(const hal::RobotState& state) override;
  void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
            hal::RobotCommand* command) override;
  /// An operator's command, as the DDS bridge would hand it on once validated (the caller
  /// validates: daemon::CommandValidator); the Sequencer applies it at its next step. Commands
  /// given between two supervisor steps: the latest wins, as with the bridge. An e-stop is also
  /// requested from the rt loop at once (LockStepScheduler::RequestEStop), as the bridge does.
  void Command(const daemon::ValidatedCommand& command);
  /// Registers the simulated map with the controller's estimate of its base pose (skipped while
  /// there is none) and publishes it on map_source() in the frame terrain.map.frame.
  void ObserveElevationMap(const HeightGrid& grid, const Eigen::Isometry3d& X_SimB,
                           double noise_stddev) override;
  std::string_view name() const override { return "daemon"; }
  std::vector<std::string> TelemetryColumnNames() const override;
  void CalcTelemetry(double* values) const override;
  std::string MetricsJson() const override;
  ControllerActivity activity() const override;

  /// The probe reports of the run so far (the probing walk's record), in order.
  const std::vector<probing::ProbeReport>& probe_reports() const { return reports_; }
  /// Its events so far (phase changes included), in order.
  const std::vector<probing::Event>& events() const { return events_; }
  /// Wall-clock time of each stride TO solve so far, s.
  const std::vector<double>& stride_to_times() const { return to_times_; }
  /// The probing leg's foothold of each stride TO request as the VFA left it (a value).
  struct FootholdRecord {
    double t_s = 0.0;  ///< when the planner answered (simulated time)
    int leg = -1;
    terrain::AdaptStatus status = terrain::AdaptStatus::kDisabled;
    Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();  ///< SEND's reference, controller's W
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      ///< the VFA's foothold (the reference
                                                        ///< unless adapted)
    bool has_region = false;
  };
  const std::vector<FootholdRecord>& foothold_records() const { return footholds_; }
  const daemon::StridePlannerComponent& stride_planner() const { return *stride_planner_; }
  const daemon::Locomotion& locomotion() const { return *locomotion_; }

  /// The controller's elevation maps (the reader is the probing state machine's SEND step: it
  /// must be the only one). Published by ObserveElevationMap.
  daemon::MapSource& map_source() { return *maps_; }

  /// The rt cycle's state after the last Step. Precondition: Reset was called.
  const daemon::DaemonState& state() const { return scheduler_->state(); }
  const daemon::StandTorques& feed_forward() const { return feed_forward_; }

 private:
  config::RobotConfig robot_;
  config::ControllerConfig controller_;
  daemon::DaemonConfig daemon_;
  daemon::StandTorques feed_forward_;
  daemon::SchedulerPeriods periods_;
  std::optional<daemon::RtCycle> cycle_;
  std::optional<daemon::Locomotion> locomotion_;
  std::optional<daemon::StridePlannerComponent> stride_planner_;
  bool probe_allowed_ = true;
  // The run's record, drained from Locomotion after each Tick (capacity reserved at Reset, so
  // that Step allocates nothing; further items are counted in dropped_records_).
  void DrainRecords(std::chrono::nanoseconds t);
  std::vector<probing::ProbeReport> reports_;
  std::vector<probing::Event> events_;
  std::vector<double> to_times_;      // wall-clock
  std::vector<double> to_cpu_times_;
  std::vector<int> to_iterations_;
  std::vector<FootholdRecord> footholds_;
  std::uint64_t dropped_records_ = 0;
  std::uint64_t seen_jobs_ = 0;
  double probing_s_ = 0.0;  // time with a foot being probed (PROBE, PROBE_AROUND)
  double walking_s_ = 0.0;  // time in a probing walk
  std::chrono::nanoseconds last_t_{0};
  daemon::CommandQueue commands_;
  std::uint64_t commands_sent_ = 0;
  std::optional<ScenarioWalk> walk_;
  bool walk_sent_ = false;
  std::unique_ptr<daemon::MapSource> maps_ = std::make_unique<daemon::MapSource>();
  std::uint64_t maps_made_ = 0;
  bool walk_started_ = false;  // the rt loop walked after the scenario's walk was sent
  bool walk_ended_ = false;    // ... and then stopped walking on its own
  // The safety supervisor's first latched fault (daemon/safety_supervisor.h): when, which, and
  // the joint it concerns (-1: none or all); metrics.json's "safety_fault".
  double safety_fault_s_ = -1.0;
  daemon::Fault safety_fault_ = daemon::Fault::kNone;
  int safety_fault_joint_ = -1;
  std::optional<daemon::Sequencer> sequencer_;
  std::optional<daemon::LockStepScheduler> scheduler_;
};

/// The ControllerFactory of `surefoot-sim run` (--controller daemon): a DaemonController that
/// walks as WalkRequestOf(context.variant) says (and throws what it throws).
std::unique_ptr<Controller> MakeDaemonController(const ControllerContext& context);

}  // namespace surefoot::sim
