#pragma once
/// @file
/// The simulated elevation map: a robot-centric 2.5D grid of terrain heights made by casting rays
/// straight down (-z of W) onto the terrain's ODE geoms, with seeded Gaussian noise, as a
/// depth-camera elevation map (Fankhauser 2018) would show the terrain: the plank field flat and
/// seemingly safe, holes where planks are missing.
///
/// The grid's axes are W's x and y (not turned with the robot), and it moves with the robot in
/// whole cells, so that a cell always covers the same patch of ground. The robot's own geoms are
/// not in the terrain and cast no shadow (no occlusion is modelled).

#include <chrono>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "sim/elevation_map_settings.h"
#include "sim/terrain.h"
#include "sim/terrain_random.h"

namespace surefoot::sim {

/// A height grid: a value. Cell (i, j) has its centre at
///     x = origin_x + i * resolution,   y = origin_y + j * resolution   (in W),
/// i in [0, rows) along x, j in [0, cols) along y, and its height at heights[i * cols + j]
/// (m in W; NaN where nothing was seen).
struct HeightGrid {
  double origin_x = 0.0;    ///< m, x of cell (0, 0)'s centre in W
  double origin_y = 0.0;    ///< m, y of cell (0, 0)'s centre in W
  double resolution = 0.0;  ///< m, cell edge
  int rows = 0;             ///< cells along x
  int cols = 0;             ///< cells along y
  std::vector<double> heights;             ///< rows * cols, NaN = unknown
  std::chrono::nanoseconds stamp{-1};      ///< simulated time of the update; -1 ns before the first

  double at(int i, int j) const { return heights[static_cast<std::size_t>(i * cols + j)]; }
  double CellX(int i) const { return origin_x + i * resolution; }
  double CellY(int j) const { return origin_y + j * resolution; }
  /// The cell containing (x, y), or false when it is off the grid.
  bool FindCell(double x, double y, int* i, int* j) const;
};

/// Makes the height grid from the terrain: an identity (non-copyable). Holds a reference to the
/// terrain, which must outlive it. Call Update between physics steps, on the thread that steps
/// the world (it reads the geoms' current poses).
class ElevationMapper {
 public:
  /// Sizes the grid from `settings` (cells per side = round(length / resolution), at least 1) and
  /// seeds the noise with `seed`. Preconditions: settings as LoadScenario validates them.
  ElevationMapper(const Terrain& terrain, const ElevationMapSettings& settings, std::uint64_t seed);
  ElevationMapper(const ElevationMapper&) = delete;
  ElevationMapper& operator=(const ElevationMapper&) = delete;
  ~ElevationMapper();

  /// Makes a new map around the base pose X_WB when `t` (simulated time) has reached the next
  /// update time (the first call always updates; then every 1 / rate_hz s). Returns whether it
  /// did. Allocates nothing. Cost: about one ray-geom test per ray and terrain geom over it.
  bool Update(std::chrono::nanoseconds t, const Eigen::Isometry3d& X_WB);

  /// The same map made over several calls, so that no single call costs more than a slice of
  /// rows (surefootd --hal sim casts on the thread that steps the world, its rt thread):
  /// StartSweep begins a map around X_WB when `t` has reached the next update time (as Update
  /// does) and casts nothing; each ContinueSweep casts the next `rows` rows of it (with their
  /// noise) and returns true once the sweep is complete, when map() becomes the new map, stamped
  /// with the sweep's start time. A sweep in progress leaves map() as it was. Allocates nothing.
  bool StartSweep(std::chrono::nanoseconds t, const Eigen::Isometry3d& X_WB);
  bool ContinueSweep(int rows);
  /// Drops the sweep in progress (map() stays the last complete map).
  void CancelSweep() { next_row_ = sweep_.rows; }
  /// Whether a sweep is in progress, and the base pose it started from.
  bool sweeping() const { return next_row_ < sweep_.rows; }
  const Eigen::Isometry3d& sweep_pose() const { return sweep_pose_; }

  /// The latest map (all NaN before the first update).
  const HeightGrid& map() const { return grid_; }
  const ElevationMapSettings& settings() const { return settings_; }

 private:
  bool Due(std::chrono::nanoseconds t);
  void Place(HeightGrid* grid, const Eigen::Vector3d& p_WB) const;
  // Casts rows [row_begin, row_end) of `grid` (from -inf) and turns them into heights with noise
  // or NaN.
  void CastRows(HeightGrid* grid, int row_begin, int row_end);

  const Terrain& terrain_;
  ElevationMapSettings settings_;
  TerrainRng rng_;
  HeightGrid grid_;
  HeightGrid sweep_;  // the map a sweep is filling; swapped into grid_ when complete
  int next_row_ = 0;  // of sweep_; sweep_.rows when no sweep is in progress
  double z_top_ = 0.0, z_bottom_ = 0.0;  // of the grid being cast
  Eigen::Isometry3d sweep_pose_ = Eigen::Isometry3d::Identity();
  std::chrono::nanoseconds period_;
  std::chrono::nanoseconds next_update_{std::chrono::nanoseconds::min()};
  dGeomID ray_;
};

/// The seed of a run's elevation-map noise, from the run's seed (its own stream, so that feeding
/// the map does not change the world's, terrain's or sensors' draws).
inline std::uint64_t ElevationMapSeed(std::uint64_t run_seed) {
  return run_seed ^ 0x6d61702d6e6f6973ULL;  // "map-nois"
}

}  // namespace surefoot::sim
