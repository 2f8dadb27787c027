#pragma once
/// @file
/// Settings of the simulated elevation map (sim/elevation_map.h), from a scenario file's
/// `elevation_map` section: a value. Ranges are those LoadScenario enforces.

namespace surefoot::sim {

struct ElevationMapSettings {
  double length = 2.0;         ///< m along x of W, centred on the robot. [0.1, 20]
  double width = 2.0;          ///< m along y of W, centred on the robot. [0.1, 20]
  double resolution = 0.02;    ///< m, cell edge. [0.005, 1]
  double rate_hz = 10.0;       ///< map updates per second of simulated time. (0, 1000]
  double noise_stddev = 0.003; ///< m, Gaussian height noise per cell and update. [0, 0.5]
  /// Rays per cell edge: n x n rays spread over each cell, the cell's height is their highest hit,
  /// as a depth sensor's many points per cell would give. With n >= 2 a slit narrower than the
  /// ray spacing resolution / n (the planks' gaps) holds at most one ray of a cell and goes
  /// unseen, as on the paper's platform. [1, 8]
  int rays_per_cell_side = 2;
  double max_height = 0.5;     ///< m above the base origin where the rays start; higher surfaces are clipped. (0, 5]
  double max_depth = 1.0;      ///< m below the base origin; nothing deeper is seen (NaN). (0, 10]
};

}  // namespace surefoot::sim
