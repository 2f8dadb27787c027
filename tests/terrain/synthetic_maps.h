#pragma once
// Synthetic elevation maps for the VFA tests: a height function sampled at the cell centres, a
// known variance, seeded noise; and the Aliengo-like leg figures and a standing base pose.

#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "terrain/elevation_map.h"
#include "terrain/vfa.h"

namespace surefoot::terrain::testing {

inline constexpr double kResolution = 0.02;   // m, the simulated map's cell
inline constexpr double kSigma = 0.003;       // m, the simulated map's noise
inline constexpr double kStandHeight = 0.40;  // m, base above the ground it stands on

/// A map of rows x cols cells of 2 cm with cell (0, 0) at (x0, y0), heights h(x, y) (NaN allowed)
/// plus Gaussian noise of `noise` m (seeded), variance `stddev`^2 where the height is known.
inline std::unique_ptr<ElevationMap> MakeMap(const std::function<double(double, double)>& h,
                                             double x0 = -1.0, double y0 = -1.0, int rows = 100,
                                             int cols = 100, double noise = 0.0,
                                             double stddev = kSigma, unsigned seed = 1) {
  auto map = std::make_unique<ElevationMap>();
  map->SetFrameName("odom");
  map->sequence = 1;
  map->stamp = std::chrono::seconds(10);
  map->origin_x = x0;
  map->origin_y = y0;
  map->resolution = kResolution;
  map->rows = rows;
  map->cols = cols;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const auto k = static_cast<std::size_t>(i * cols + j);
      const double z = h(map->CellX(i), map->CellY(j));
      const double e = noise * gauss(rng);
      map->heights[k] = static_cast<float>(std::isfinite(z) ? z + e : z);
      map->variances[k] = static_cast<float>(std::isfinite(z) ? stddev * stddev : std::nan(""));
    }
  }
  return map;
}

/// The map's own time: maps made by MakeMap are fresh at this instant.
inline std::chrono::nanoseconds MapTime() { return std::chrono::seconds(10); }

/// Leg figures like the Aliengo's (config/aliengo.urdf): thigh joints at (+-0.2399, +-0.134, 0)
/// in B, thigh and calf 0.25 m, foot radius 0.0265 m.
inline VfaSettings TestSettings() {
  VfaSettings s;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double x = leg < 2 ? 0.2399 : -0.2399;
    const double y = leg % 2 == 0 ? -0.134 : 0.134;
    s.legs[static_cast<std::size_t>(leg)] = VfaLeg{Eigen::Vector3d(x, y, 0.0), 0.25, 0.25};
  }
  return s;
}

/// The base pose that puts leg `leg`'s thigh joint above (x, y) at kStandHeight above `ground`.
inline Eigen::Isometry3d BaseAbove(int leg, double x, double y, double ground) {
  const VfaSettings s = TestSettings();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d& p_BT = s.legs[static_cast<std::size_t>(leg)].p_BThigh;
  X_WB.translation() = Eigen::Vector3d(x - p_BT.x(), y - p_BT.y(), ground + kStandHeight);
  return X_WB;
}

/// A query for leg FR touching down at (x, y) on ground of height `ground`, lifting off 10 cm
/// behind, the base standing over the reference.
inline FootholdQuery QueryAt(double x, double y, double ground, int leg = 0) {
  FootholdQuery q;
  q.leg = leg;
  q.p_ref_W = Eigen::Vector3d(x, y, ground + 0.0265);
  q.p_liftoff_W = Eigen::Vector3d(x - 0.10, y, ground + 0.0265);
  q.X_WB_touchdown = BaseAbove(leg, x, y, ground);
  return q;
}

}  // namespace surefoot::terrain::testing
