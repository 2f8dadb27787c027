#pragma once
/// @file
/// The simulated elevation map as the controller sees it (library surefoot::sim_daemon, above the
/// sim library: it writes terrain::ElevationMap into daemon::MapSource): ToControllerMap
/// registers a ray-cast map into the controller's frame, and SimMapFeed feeds it to a running
/// daemon, for `surefootd --hal sim`, whose rt thread steps the in-process world inside hal Read.
/// A post-step
/// hook of the world sweeps the ray caster (sim/elevation_map.h) over the terrain in slices, a
/// few rows per physics step so that one map is spread over most of its period instead of
/// stalling one rt cycle, registers each complete map with the controller's odometry at the
/// sweep's start (sim::ToControllerMap) and publishes it on a MapSource (daemon/map_source.h),
/// of which the feed is the only writer.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "daemon/map_source.h"
#include "sim/elevation_map.h"
#include "sim/simulation.h"
#include "terrain/elevation_map.h"

namespace surefoot::sim {

/// The simulated map as the controller sees it (terrain::ElevationMap): registered in the
/// controller's odometry frame W with the pose the controller estimated, as a depth-camera map on
/// the robot is registered with its odometry. The sensor saw the terrain from the true base pose
/// X_SimB (S: the simulator's world); the controller believed itself at X_WB. The grid moves by
/// p_WB - p_SimB; the rotation between the frames is left out (both take their yaw from the
/// IMU, which the simulated one gives without drift, sim/sensors.h), so the grid keeps its axes.
/// Each known cell's variance is noise_stddev^2 (the sensor's own noise); unknown cells are NaN
/// in both. Allocates nothing.
void ToControllerMap(const HeightGrid& grid, const Eigen::Isometry3d& X_SimB,
                     const Eigen::Isometry3d& X_WB, double noise_stddev, std::string_view frame,
                     std::uint64_t sequence, terrain::ElevationMap* out);

/// An identity (non-copyable). `sim` and `sink` must outlive it.
class SimMapFeed {
 public:
  /// The controller's estimate of its base pose in its odometry frame W now and the time of that
  /// estimate on the controller's clock (DaemonState::time: surefootd's monotonic clock, not the
  /// world's simulated time), or false while it has none (the sweep is then skipped). Called on
  /// the thread that steps the world.
  using Odometry = std::function<bool(Eigen::Isometry3d* X_WB, std::chrono::nanoseconds* now)>;

  /// Adds the hook to sim's world. `settings` as LoadScenario validates them; maps are stamped
  /// with the odometry's time at the sweep's start (the controller's clock, on which the VFA
  /// ages them) and named `frame`.
  SimMapFeed(Simulation& sim, const ElevationMapSettings& settings, std::uint64_t seed,
             std::string frame, daemon::MapSource& sink, Odometry odometry);
  SimMapFeed(const SimMapFeed&) = delete;
  SimMapFeed& operator=(const SimMapFeed&) = delete;
  /// Removes the hook.
  ~SimMapFeed();

  /// Rows of the map cast per physics step.
  int rows_per_step() const { return rows_per_step_; }
  /// Any thread: maps published, and sweeps skipped for want of odometry.
  std::uint64_t published() const { return published_.load(std::memory_order_relaxed); }
  std::uint64_t skipped() const { return skipped_.load(std::memory_order_relaxed); }

 private:
  void OnStep();

  Simulation& sim_;
  ElevationMapper mapper_;
  std::string frame_;
  daemon::MapSource& sink_;
  Odometry odometry_;
  int rows_per_step_ = 1;
  int hook_ = 0;
  Eigen::Isometry3d X_WB_at_start_ = Eigen::Isometry3d::Identity();
  std::chrono::nanoseconds stamp_at_start_{0};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> skipped_{0};
};

}  // namespace surefoot::sim
