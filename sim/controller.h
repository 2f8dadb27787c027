#pragma once
/// @file
/// The lock-step controller interface: a pure step over explicit inputs and outputs, with no
/// threads, clocks or I/O of its own. The scenario runner calls it at the controller rate
/// (250 Hz) in simulated time; the daemon's lock-step scheduler implements it with the real
/// controller (estimation, MPC, WBC, probing) so that a headless run exercises the same code.

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "hal/hardware.h"
#include "sim/ground_truth.h"

namespace surefoot::sim {

struct HeightGrid;  // sim/elevation_map.h

/// What a controller says it is doing, for the run's metrics (the runner judges it with the
/// ground truth): a value. A controller without a balance mode reports the defaults.
struct ControllerActivity {
  bool balancing = false;  ///< a balance controller (the WBC) holds the robot
  /// Balancing on four feet with the stand height reached (not in a three-leg stance).
  bool standing = false;
  double stand_height_m = 0.0;  ///< trunk origin above the ground the stand holds, m
  int lifted_leg = -1;          ///< leg of a three-leg stance in progress (0..3), -1 if none
  bool foot_up = false;         ///< that leg's foot is planned off the ground
  bool foot_held = false;       ///< ... and held up (between lift and put-down)
  /// The operator's walk ended on the controller's own decision (a probing walk's RETURN_SAFE
  /// when every alternative failed, a stance collapse, a failed plan, or a foot held up on
  /// three legs where its safe foothold had gone): it waits for the operator, so the run has
  /// nothing more to show once the robot stands.
  bool walk_ended = false;
};

/// A controller in lock-step with the simulator: an identity (non-copyable).
class Controller {
 public:
  Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;
  virtual ~Controller() = default;

  /// Starts (or restarts) from the measured `state` (its stamp is the start time). Not
  /// real-time; may allocate.
  virtual void Reset(const hal::RobotState& state) = 0;

  /// One control cycle at simulated time `t` (the stamp of `state`): reads the measurement and
  /// writes every joint of `command`. Real-time: allocates nothing, throws nothing.
  virtual void Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                    hal::RobotCommand* command) = 0;

  /// Ground truth before the coming Step, only when the run asks for it (`--truth-to-controller`,
  /// for debugging a controller against a perfect estimate); never otherwise. Default: ignored.
  virtual void ObserveGroundTruth(const RobotTruth& /*truth*/) {}

  /// A new simulated elevation map before the coming Step, when the run feeds one (a map-aided
  /// walk): `grid` as the ray caster made it in the simulator's world, sensed from the true base
  /// pose X_SimB, with Gaussian noise of `noise_stddev` m per cell. The controller registers it
  /// with its own estimate (sim::ToControllerMap), as a robot registers a depth-camera map with
  /// its odometry. Default: ignored. Not real-time (called at the map's rate, about 10 Hz).
  virtual void ObserveElevationMap(const HeightGrid& /*grid*/, const Eigen::Isometry3d& /*X_SimB*/,
                                   double /*noise_stddev*/) {}

  /// What it is doing after the last Step. Default: nothing to report.
  virtual ControllerActivity activity() const { return {}; }

  /// Names of the controller's own telemetry columns (its view of the robot: estimates, plans),
  /// appended to telemetry.csv after the runner's; default none. Called once, after Reset.
  virtual std::vector<std::string> TelemetryColumnNames() const { return {}; }
  /// Their values after the last Step, one per name (NaN where not applicable). Real-time: it
  /// only writes into `values`.
  virtual void CalcTelemetry(double* /*values*/) const {}
  /// Members the controller adds to metrics.json: JSON text of `"name": value` pairs, comma
  /// separated, without the braces; default none. Called once, when the run ends.
  virtual std::string MetricsJson() const { return {}; }

  /// Short name, as on the command line ("stand").
  virtual std::string_view name() const = 0;
};

}  // namespace surefoot::sim
