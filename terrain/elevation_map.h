#pragma once
/// @file
/// The elevation map as the controller sees it (library surefoot::terrain): a robot-centric 2.5D
/// grid of terrain heights and their variances in the controller's odometry frame W (paper
/// Sec. II-A, after Fankhauser et al. 2018), with its frame name, origin, resolution, size and
/// stamp. The grid's axes are W's x and y. Whoever makes one (the simulator's ray caster, the DDS
/// map intake) fills it in place; the VFA (terrain/vfa.h) reads it.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace surefoot::terrain {

/// One elevation map: a value with a fixed capacity (kMaxCells cells, about 512 KiB: keep it off
/// the stack; copy-assigning one into another allocates nothing). Cell (i, j) has its centre at
///     x = origin_x + i * resolution,   y = origin_y + j * resolution   (m in `frame`),
/// i in [0, rows) along x, j in [0, cols) along y; its height (m, z in `frame`) is
/// heights[i * cols + j] and the variance of that height (m^2) variances[i * cols + j]; both NaN
/// where nothing is known. Cells beyond rows * cols are unspecified.
struct ElevationMap {
  static constexpr int kMaxCells = 65536;    ///< 256 x 256, as the IDL's MAX_MAP_CELLS
  static constexpr int kFrameCapacity = 32;  ///< frame name bytes, NUL included

  std::array<char, kFrameCapacity> frame{};  ///< NUL-terminated name of the frame ("odom")
  std::uint64_t sequence = 0;                ///< the source's number of this map (1, 2, ...)
  /// Controller time (monotonic, or simulated) at which the terrain looked like this; -1 ns for
  /// a map never filled.
  std::chrono::nanoseconds stamp{-1};
  double origin_x = 0.0;                   ///< m, x of cell (0, 0)'s centre
  double origin_y = 0.0;                   ///< m, y of cell (0, 0)'s centre
  double resolution = 0.0;                 ///< m, cell edge, > 0 in a filled map
  int rows = 0;                            ///< cells along x
  int cols = 0;                            ///< cells along y; rows * cols <= kMaxCells
  std::array<float, kMaxCells> heights;    ///< m, NaN = unknown
  std::array<float, kMaxCells> variances;  ///< m^2, NaN = unknown

  /// Whether the map holds any cell (rows, cols >= 1 and a positive resolution).
  bool empty() const { return rows < 1 || cols < 1 || !(resolution > 0.0); }
  int cell_count() const { return rows * cols; }
  /// Preconditions (not checked): 0 <= i < rows, 0 <= j < cols.
  double height(int i, int j) const { return heights[static_cast<std::size_t>(i * cols + j)]; }
  double variance(int i, int j) const { return variances[static_cast<std::size_t>(i * cols + j)]; }
  double CellX(int i) const { return origin_x + i * resolution; }
  double CellY(int j) const { return origin_y + j * resolution; }
  /// The cell containing (x, y), or false when it is off the grid (or the map is empty).
  bool FindCell(double x, double y, int* i, int* j) const {
    if (empty()) return false;
    const double fi = std::round((x - origin_x) / resolution);
    const double fj = std::round((y - origin_y) / resolution);
    if (!(fi >= 0.0 && fi < rows && fj >= 0.0 && fj < cols)) return false;
    *i = static_cast<int>(fi);
    *j = static_cast<int>(fj);
    return true;
  }
  /// Height at (x, y) by the cell containing it; NaN off the grid or where unknown.
  double HeightAt(double x, double y) const {
    int i = 0, j = 0;
    return FindCell(x, y, &i, &j) ? height(i, j) : std::nan("");
  }

  std::string_view frame_name() const;
  /// Sets `frame` (names longer than kFrameCapacity - 1 bytes are cut there).
  void SetFrameName(std::string_view name);
};

/// Age of `map` at controller time `now`, s (negative for a stamp after `now`).
inline double MapAgeSeconds(const ElevationMap& map, std::chrono::nanoseconds now) {
  return std::chrono::duration<double>(now - map.stamp).count();
}

}  // namespace surefoot::terrain
