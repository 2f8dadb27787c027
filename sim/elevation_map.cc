#include "sim/elevation_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surefoot::sim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Rays start just above and end just below a geom's bounding box, so they cannot miss its faces.
constexpr double kRayMargin = 1e-3;

// The sub-ray indices [first, last] whose coordinate base + k * step lies in [lo, hi], clipped to
// [0, count); first > last when none does.
void RayIndexRange(double lo, double hi, double base, double step, int count, int* first, int* last) {
  const double a = std::ceil((lo - base) / step);
  const double b = std::floor((hi - base) / step);
  *first = static_cast<int>(std::clamp(a, 0.0, static_cast<double>(count)));
  *last = static_cast<int>(std::clamp(b, -1.0, static_cast<double>(count - 1)));
}
}  // namespace

bool HeightGrid::FindCell(double x, double y, int* i, int* j) const {
  const double fi = std::round((x - origin_x) / resolution);
  const double fj = std::round((y - origin_y) / resolution);
  if (!(fi >= 0.0 && fi < rows && fj >= 0.0 && fj < cols)) return false;
  *i = static_cast<int>(fi);
  *j = static_cast<int>(fj);
  return true;
}

ElevationMapper::ElevationMapper(const Terrain& terrain, const ElevationMapSettings& settings,
                                 std::uint64_t seed)
    : terrain_(terrain),
      settings_(settings),
      rng_(seed),
      period_(std::chrono::nanoseconds(std::llround(1e9 / settings.rate_hz))),
      ray_(dCreateRay(nullptr, 1.0)) {
  grid_.resolution = settings.resolution;
  grid_.rows = std::max(1, static_cast<int>(std::lround(settings.length / settings.resolution)));
  grid_.cols = std::max(1, static_cast<int>(std::lround(settings.width / settings.resolution)));
  grid_.heights.assign(static_cast<std::size_t>(grid_.rows * grid_.cols), kNaN);
  sweep_ = grid_;
  next_row_ = sweep_.rows;
}

ElevationMapper::~ElevationMapper() { dGeomDestroy(ray_); }

bool ElevationMapper::Due(std::chrono::nanoseconds t) {
  if (t < next_update_) return false;
  if (next_update_ == std::chrono::nanoseconds::min()) {
    next_update_ = t + period_;
  } else {
    while (next_update_ <= t) next_update_ += period_;  // keep the phase of the schedule
  }
  return true;
}

void ElevationMapper::Place(HeightGrid* grid, const Eigen::Vector3d& p_WB) const {
  const double res = grid->resolution;
  // Whole-cell steps: cell centres stay on the world lattice k * resolution.
  grid->origin_x = (std::round(p_WB.x() / res) - grid->rows / 2) * res;
  grid->origin_y = (std::round(p_WB.y() / res) - grid->cols / 2) * res;
}

bool ElevationMapper::Update(std::chrono::nanoseconds t, const Eigen::Isometry3d& X_WB) {
  if (!Due(t)) return false;
  const Eigen::Vector3d p_WB = X_WB.translation();
  Place(&grid_, p_WB);
  z_top_ = p_WB.z() + settings_.max_height;
  z_bottom_ = p_WB.z() - settings_.max_depth;
  CastRows(&grid_, 0, grid_.rows);
  grid_.stamp = t;
  return true;
}

bool ElevationMapper::StartSweep(std::chrono::nanoseconds t, const Eigen::Isometry3d& X_WB) {
  if (!Due(t)) return false;
  const Eigen::Vector3d p_WB = X_WB.translation();
  Place(&sweep_, p_WB);
  z_top_ = p_WB.z() + settings_.max_height;
  z_bottom_ = p_WB.z() - settings_.max_depth;
  sweep_.stamp = t;
  sweep_pose_ = X_WB;
  next_row_ = 0;
  return true;
}

bool ElevationMapper::ContinueSweep(int rows) {
  if (!sweeping()) return false;
  const int end = std::min(sweep_.rows, next_row_ + std::max(1, rows));
  CastRows(&sweep_, next_row_, end);
  next_row_ = end;
  if (sweeping()) return false;
  std::swap(grid_, sweep_);  // swaps the vectors' buffers: no allocation
  sweep_.rows = grid_.rows;  // (same shape)
  next_row_ = sweep_.rows;
  return true;
}

void ElevationMapper::CastRows(HeightGrid* grid, int row_begin, int row_end) {
  const int n = settings_.rays_per_cell_side;
  const double res = grid->resolution;
  const double step = res / n;
  const int rays_y = grid->cols * n;
  const double z_top = z_top_, z_bottom = z_bottom_;
  // Sub-ray (a, b) runs down through x = x_base + a step, y = y_base + b step, in cell (a/n, b/n).
  const double x_base = grid->origin_x - 0.5 * res + 0.5 * step;
  const double y_base = grid->origin_y - 0.5 * res + 0.5 * step;
  const int cols = grid->cols;
  double* heights = grid->heights.data();
  std::fill(heights + static_cast<std::ptrdiff_t>(row_begin) * cols,
            heights + static_cast<std::ptrdiff_t>(row_end) * cols,
            -std::numeric_limits<double>::infinity());
  const int ray_begin = row_begin * n;
  const int ray_end = row_end * n;  // exclusive

  for (dGeomID geom : terrain_.geoms()) {
    if (dGeomGetClass(geom) == dPlaneClass) {
      // Infinite planes have no bounding box to cull with; a ray meets one at a closed-form height.
      dVector4 plane;  // a x + b y + c z = d
      dGeomPlaneGetParams(geom, plane);
      if (plane[2] <= 0.0) continue;  // seen edge-on or from below
      for (int a = ray_begin; a < ray_end; ++a) {
        const double x = x_base + a * step;
        double* row = heights + (a / n) * cols;
        for (int b = 0; b < rays_y; ++b) {
          const double y = y_base + b * step;
          const double z = (plane[3] - plane[0] * x - plane[1] * y) / plane[2];
          if (z <= z_top && z >= z_bottom) row[b / n] = std::max(row[b / n], z);
        }
      }
      continue;
    }
    dReal aabb[6];  // min x, max x, min y, max y, min z, max z
    dGeomGetAABB(geom, aabb);
    if (aabb[5] < z_bottom || aabb[4] > z_top) continue;
    int a0 = 0, a1 = -1, b0 = 0, b1 = -1;
    RayIndexRange(aabb[0], aabb[1], x_base, step, ray_end, &a0, &a1);
    RayIndexRange(aabb[2], aabb[3], y_base, step, rays_y, &b0, &b1);
    a0 = std::max(a0, ray_begin);
    if (a0 > a1 || b0 > b1) continue;
    const double start = std::min(aabb[5] + kRayMargin, z_top);
    const double end = std::max(aabb[4] - kRayMargin, z_bottom);
    dGeomRaySetLength(ray_, start - end);
    for (int a = a0; a <= a1; ++a) {
      const double x = x_base + a * step;
      double* row = heights + (a / n) * cols;
      for (int b = b0; b <= b1; ++b) {
        dGeomRaySet(ray_, x, y_base + b * step, start, 0.0, 0.0, -1.0);
        dContactGeom contact;
        if (dCollide(ray_, geom, 1, &contact, sizeof contact) > 0) {
          row[b / n] = std::max(row[b / n], static_cast<double>(contact.pos[2]));
        }
      }
    }
  }
  const double sigma = settings_.noise_stddev;
  for (double* h = heights + static_cast<std::ptrdiff_t>(row_begin) * cols;
       h < heights + static_cast<std::ptrdiff_t>(row_end) * cols; ++h) {
    if (*h >= z_bottom) {
      if (sigma > 0.0) *h += sigma * rng_.Gaussian();
    } else {
      *h = kNaN;  // nothing seen within range: a hole, or out of range
    }
  }
}

}  // namespace surefoot::sim
