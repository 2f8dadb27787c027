#include "terrain/vfa.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "model/robot_model.h"

namespace surefoot::terrain {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// The disc of cells within `radius` (m) of a cell: offsets (di, dj) with di^2 + dj^2 <= r^2,
// r = radius / resolution (in cells), at least the eight neighbours.
struct Disc {
  int reach = 1;          // max |di|, |dj|
  double r2_cells = 2.0;  // r^2 in cells^2
};

Disc DiscOf(double radius, double resolution) {
  Disc d;
  const double r = std::max(radius / resolution, std::sqrt(2.0));
  d.reach = static_cast<int>(std::floor(r + 1e-9));
  d.r2_cells = r * r + 1e-9;
  return d;
}

// Calls f(di, dj, height) for each cell of `disc` around (i, j) that lies on the map and has a
// known height, row by row.
template <typename F>
void ForEachKnownInDisc(const ElevationMap& map, const Disc& disc, int i, int j, F&& f) {
  for (int di = -disc.reach; di <= disc.reach; ++di) {
    for (int dj = -disc.reach; dj <= disc.reach; ++dj) {
      if (di * di + dj * dj > disc.r2_cells) continue;
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || ii >= map.rows || jj < 0 || jj >= map.cols) continue;
      const double hn = map.height(ii, jj);
      if (!std::isfinite(hn)) continue;
      f(di, dj, hn);
    }
  }
}

// Terrain-only criteria of map cell (i, j): missing, uncertain, edge, rough, steep.
CellVerdict JudgeTerrain(const ElevationMap& map, const VfaSettings& s, const Disc& edge,
                         const Disc& rough, int i, int j) {
  const double h = map.height(i, j);
  if (!std::isfinite(h)) return CellVerdict::kMissing;
  const double var = map.variance(i, j);
  if (!(var >= 0.0) || var > s.max_height_stddev_m * s.max_height_stddev_m) {
    return CellVerdict::kUncertain;
  }
  for (int di = -edge.reach; di <= edge.reach; ++di) {
    for (int dj = -edge.reach; dj <= edge.reach; ++dj) {
      if (di * di + dj * dj > edge.r2_cells || (di == 0 && dj == 0)) continue;
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || ii >= map.rows || jj < 0 || jj >= map.cols) return CellVerdict::kEdge;
      const double hn = map.height(ii, jj);
      if (!std::isfinite(hn) || std::abs(hn - h) > s.edge_height_m) return CellVerdict::kEdge;
    }
  }
  // Least squares plane z = a dx + b dy + c over the known cells of the roughness disc (dx, dy in
  // cells; the cell itself is known, so the system has at least the cells the edge test saw).
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  int n = 0;
  ForEachKnownInDisc(map, rough, i, j, [&](int di, int dj, double hn) {
    const Eigen::Vector3d phi(di, dj, 1.0);
    N.noalias() += phi * phi.transpose();
    r.noalias() += phi * (hn - h);
    ++n;
  });
  if (n < 3) return CellVerdict::kRough;  // cannot tell: treat as rough
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return CellVerdict::kRough;
  const Eigen::Vector3d coef = ldlt.solve(r);
  double worst = 0.0;
  ForEachKnownInDisc(map, rough, i, j, [&](int di, int dj, double hn) {
    const double fit = coef.x() * di + coef.y() * dj + coef.z();
    worst = std::max(worst, std::abs(hn - h - fit));
  });
  if (worst > s.max_roughness_m) return CellVerdict::kRough;
  const double gradient = std::hypot(coef.x(), coef.y()) / map.resolution;
  if (std::atan(gradient) > s.max_slope_rad) return CellVerdict::kSteep;
  return CellVerdict::kSafe;
}

// The query-dependent criteria for the foot centre at p_F: reach, calf, swing.
CellVerdict JudgeLeg(const ElevationMap& map, const VfaSettings& s, const FootholdQuery& q,
                     const Eigen::Vector3d& p_F) {
  const VfaLeg& leg = s.legs[static_cast<std::size_t>(q.leg)];
  const Eigen::Vector3d p_T = q.X_WB_touchdown * leg.p_BThigh;
  const Eigen::Vector3d d_TF = p_F - p_T;
  const double d = d_TF.norm();
  if (!(d <= s.max_leg_extension_m && d >= s.min_leg_extension_m)) return CellVerdict::kUnreachable;

  if (q.X_WB_touchdown.linear().col(1).cross(d_TF).norm() < 1e-6 * d) {
    return CellVerdict::kUnreachable;  // the foot on the thigh axis
  }
  const Eigen::Vector3d p_K = CalcKneePosition(leg, q.X_WB_touchdown, p_F);

  // Calf capsule from just beyond the foot sphere up to the knee, every half cell.
  const Eigen::Vector3d calf = p_K - p_F;
  const double calf_length = calf.norm();
  const double step = 0.5 * map.resolution;
  const double start = s.foot_radius_m + s.shin_radius_m;
  for (double t = start; t <= calf_length; t += step) {
    const Eigen::Vector3d p = p_F + (t / calf_length) * calf;
    const double h = map.HeightAt(p.x(), p.y());
    if (std::isfinite(h) && p.z() - s.shin_radius_m < h) return CellVerdict::kLegCollision;
  }

  // Swing: lift-off to touch-down along the straight line plus the bump 16 s^2 (1 - s)^2, the
  // foot's lowest point against the terrain, away from the two ends (where the foot stands).
  const Eigen::Vector3d line = p_F - q.p_liftoff_W;
  const double horizontal = line.head<2>().norm();
  const int samples = std::max(8, static_cast<int>(std::ceil(horizontal / step)));
  for (int k = 1; k < samples; ++k) {
    const double sk = static_cast<double>(k) / samples;
    const double bump = 16.0 * sk * sk * (1.0 - sk) * (1.0 - sk);
    const Eigen::Vector3d p =
        q.p_liftoff_W + sk * line + Eigen::Vector3d(0, 0, s.step_height_m * bump);
    if ((p.head<2>() - q.p_liftoff_W.head<2>()).norm() < s.foot_radius_m ||
        (p.head<2>() - p_F.head<2>()).norm() < s.foot_radius_m) {
      continue;
    }
    const double h = map.HeightAt(p.x(), p.y());
    if (std::isfinite(h) && h > p.z() - s.foot_radius_m + s.swing_tolerance_m) {
      return CellVerdict::kSwingCollision;
    }
  }
  return CellVerdict::kSafe;
}

bool QueryFinite(const FootholdQuery& q) {
  return q.leg >= 0 && q.leg < kNumLegs && q.p_ref_W.allFinite() && q.p_liftoff_W.allFinite() &&
         q.X_WB_touchdown.matrix().allFinite();
}

// Whether cells [u0, u1] x [v0, v1] of the window are all safe.
bool AllSafe(const FootholdAdaptation& out, int u0, int u1, int v0, int v1) {
  if (u0 < 0 || v0 < 0 || u1 >= out.window || v1 >= out.window) return false;
  for (int u = u0; u <= u1; ++u) {
    for (int v = v0; v <= v1; ++v) {
      if (out.verdict(u, v) != CellVerdict::kSafe) return false;
    }
  }
  return true;
}

void NoRegion(AdaptStatus status, FootholdAdaptation* out) {
  out->status = status;
  out->p_W = out->p_ref_W;
  out->has_region = false;
  out->chosen_u = out->chosen_v = -1;
}

}  // namespace

Eigen::Vector3d CalcKneePosition(const VfaLeg& leg, const Eigen::Isometry3d& X_WB,
                                 const Eigen::Vector3d& p_WF) {
  const Eigen::Vector3d p_T = X_WB * leg.p_BThigh;
  const Eigen::Vector3d d_TF = p_WF - p_T;
  const double d = d_TF.norm();
  if (!(d > 0.0)) return p_T;
  const Eigen::Vector3d u = d_TF / d;
  // y_B x u points backward (-x of B) for a foot below the thigh joint.
  Eigen::Vector3d w = X_WB.linear().col(1).cross(u);
  const double w_norm = w.norm();
  if (w_norm < 1e-9) return p_T + leg.thigh_length * u;
  w /= w_norm;
  const double L1 = leg.thigh_length, L2 = leg.calf_length;
  const double a = std::min((L1 * L1 - L2 * L2 + d * d) / (2.0 * d), L1);
  return p_T + a * u + std::sqrt(std::max(0.0, L1 * L1 - a * a)) * w;
}

std::string_view ToString(CellVerdict verdict) {
  switch (verdict) {
    case CellVerdict::kSafe: return "safe";
    case CellVerdict::kMissing: return "missing";
    case CellVerdict::kUncertain: return "uncertain";
    case CellVerdict::kEdge: return "edge";
    case CellVerdict::kRough: return "rough";
    case CellVerdict::kSteep: return "steep";
    case CellVerdict::kUnreachable: return "unreachable";
    case CellVerdict::kLegCollision: return "leg_collision";
    case CellVerdict::kSwingCollision: return "swing_collision";
  }
  return "unknown";
}

std::string_view ToString(AdaptStatus status) {
  switch (status) {
    case AdaptStatus::kAdapted: return "adapted";
    case AdaptStatus::kDisabled: return "disabled";
    case AdaptStatus::kNoMap: return "no_map";
    case AdaptStatus::kMapTooOld: return "map_too_old";
    case AdaptStatus::kOffMap: return "off_map";
    case AdaptStatus::kNoSafeCell: return "no_safe_cell";
    case AdaptStatus::kBadQuery: return "bad_query";
  }
  return "unknown";
}

void ValidateVfaSettings(const VfaSettings& s) {
  const auto fail = [](const char* field, double value, const char* range) {
    std::ostringstream text;
    text << "terrain.vfa." << field << " = " << value << " is out of range: " << range;
    throw std::invalid_argument(text.str());
  };
  const auto positive = [&](const char* field, double value, double max, const char* range) {
    if (!(value > 0.0 && value <= max)) fail(field, value, range);
  };
  positive("max_map_age_s", s.max_map_age_s, 10.0, "(0, 10] s");
  if (s.window_cells < 3 || s.window_cells > VfaSettings::kMaxWindowCells ||
      s.window_cells % 2 == 0) {
    fail("window_cells", s.window_cells, "an odd integer in [3, 31]");
  }
  positive("max_height_stddev_m", s.max_height_stddev_m, 1.0, "(0, 1] m");
  positive("edge_radius_m", s.edge_radius_m, 0.5, "(0, 0.5] m");
  positive("edge_height_m", s.edge_height_m, 1.0, "(0, 1] m");
  positive("roughness_radius_m", s.roughness_radius_m, 0.5, "(0, 0.5] m");
  positive("max_roughness_m", s.max_roughness_m, 1.0, "(0, 1] m");
  positive("max_slope_rad", s.max_slope_rad, 1.5, "(0, 1.5] rad");
  positive("max_leg_extension_m", s.max_leg_extension_m, 2.0, "(0, 2] m");
  if (!(s.min_leg_extension_m >= 0.0 && s.min_leg_extension_m < s.max_leg_extension_m)) {
    fail("min_leg_extension_m", s.min_leg_extension_m, "[0, max_leg_extension_m)");
  }
  positive("shin_radius_m", s.shin_radius_m, 0.2, "(0, 0.2] m");
  if (!(s.swing_tolerance_m >= 0.0 && s.swing_tolerance_m <= 0.1)) {
    fail("swing_tolerance_m", s.swing_tolerance_m, "[0, 0.1] m");
  }
  positive("step_height_m", s.step_height_m, 0.3, "(0, 0.3] m");
  positive("foot_radius_m", s.foot_radius_m, 0.2, "(0, 0.2] m");
  for (const VfaLeg& leg : s.legs) {
    if (!leg.p_BThigh.allFinite()) fail("legs.p_BThigh", kNaN, "finite");
    positive("legs.thigh_length", leg.thigh_length, 2.0, "(0, 2] m");
    positive("legs.calf_length", leg.calf_length, 2.0, "(0, 2] m");
  }
}

std::array<VfaLeg, kNumLegs> MakeVfaLegs(const model::RobotModel& model) {
  std::array<VfaLeg, kNumLegs> legs{};
  for (int l = 0; l < kNumLegs; ++l) {
    const model::LegGeometry& g = model.leg_geometry(l);
    VfaLeg& leg = legs[static_cast<std::size_t>(l)];
    leg.p_BThigh = g.p_BHip + Eigen::Vector3d(0.0, g.hip_to_thigh_y, 0.0);
    leg.thigh_length = g.thigh_length;
    leg.calf_length = g.calf_length;
  }
  return legs;
}

void Adapt(const ElevationMap* map, const VfaSettings& s, const FootholdQuery& q,
           std::chrono::nanoseconds now, FootholdAdaptation* out) {
  out->leg = q.leg;
  out->p_ref_W = q.p_ref_W;
  out->map_age_s = 0.0;
  out->window = 0;
  out->safe_cells = 0;
  out->region = SafeRegion{};
  if (!s.enabled) return NoRegion(AdaptStatus::kDisabled, out);
  if (!QueryFinite(q)) return NoRegion(AdaptStatus::kBadQuery, out);
  if (map == nullptr || map->empty()) return NoRegion(AdaptStatus::kNoMap, out);
  out->map_age_s = MapAgeSeconds(*map, now);
  if (!(std::abs(out->map_age_s) <= s.max_map_age_s)) return NoRegion(AdaptStatus::kMapTooOld, out);
  int ic = 0, jc = 0;
  if (!map->FindCell(q.p_ref_W.x(), q.p_ref_W.y(), &ic, &jc)) {
    return NoRegion(AdaptStatus::kOffMap, out);
  }

  // The foothold height map and each cell's verdict.
  const int n = s.window_cells;
  const int c = n / 2;
  out->window = n;
  out->resolution = map->resolution;
  out->i0 = ic - c;
  out->j0 = jc - c;
  out->x0 = map->CellX(out->i0);
  out->y0 = map->CellY(out->j0);
  const Disc edge = DiscOf(s.edge_radius_m, map->resolution);
  const Disc rough = DiscOf(s.roughness_radius_m, map->resolution);
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      const auto k = static_cast<std::size_t>(u * n + v);
      const int i = out->i0 + u, j = out->j0 + v;
      if (i < 0 || i >= map->rows || j < 0 || j >= map->cols) {
        out->heights[k] = kNaNf;
        out->verdicts[k] = CellVerdict::kMissing;
        continue;
      }
      const double h = map->height(i, j);
      out->heights[k] = static_cast<float>(h);
      CellVerdict verdict = JudgeTerrain(*map, s, edge, rough, i, j);
      if (verdict == CellVerdict::kSafe) {
        const Eigen::Vector3d p_F(out->CellX(u), out->CellY(v), h + s.foot_radius_m);
        verdict = JudgeLeg(*map, s, q, p_F);
      }
      out->verdicts[k] = verdict;
      if (verdict == CellVerdict::kSafe) ++out->safe_cells;
    }
  }
  if (out->safe_cells == 0) return NoRegion(AdaptStatus::kNoSafeCell, out);

  // The safe cell closest to the reference (its own, if safe; ties: the first in (u, v) order).
  int best_u = -1, best_v = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      if (out->verdict(u, v) != CellVerdict::kSafe) continue;
      const double dx = out->CellX(u) - q.p_ref_W.x();
      const double dy = out->CellY(v) - q.p_ref_W.y();
      const double d2 = (u == c && v == c) ? -1.0 : dx * dx + dy * dy;
      if (d2 < best_d2) {
        best_d2 = d2;
        best_u = u;
        best_v = v;
      }
    }
  }
  out->chosen_u = best_u;
  out->chosen_v = best_v;

  // Grow a rectangle of safe cells around it, a row or column at a time (+x, -x, +y, -y).
  int u0 = best_u, u1 = best_u, v0 = best_v, v1 = best_v;
  for (bool grew = true; grew;) {
    grew = false;
    if (AllSafe(*out, u1 + 1, u1 + 1, v0, v1)) {
      ++u1;
      grew = true;
    }
    if (AllSafe(*out, u0 - 1, u0 - 1, v0, v1)) {
      --u0;
      grew = true;
    }
    if (AllSafe(*out, u0, u1, v1 + 1, v1 + 1)) {
      ++v1;
      grew = true;
    }
    if (AllSafe(*out, u0, u1, v0 - 1, v0 - 1)) {
      --v0;
      grew = true;
    }
  }
  out->region_cells = {u0, u1, v0, v1};

  // The plane through the region's heights: z = a (x - xc) + b (y - yc) + hc.
  const double xc = out->CellX(best_u), yc = out->CellY(best_v);
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int u = u0; u <= u1; ++u) {
    for (int v = v0; v <= v1; ++v) {
      const Eigen::Vector3d phi(out->CellX(u) - xc, out->CellY(v) - yc, 1.0);
      N.noalias() += phi * phi.transpose();
      r.noalias() += phi * out->height(u, v);
    }
  }
  // A single row or column leaves the plane's tilt across it free: regularise toward level.
  N(0, 0) += 1e-9;
  N(1, 1) += 1e-9;
  const Eigen::Vector3d plane = N.ldlt().solve(r);
  const auto surface = [&](double x, double y) {
    return plane.x() * (x - xc) + plane.y() * (y - yc) + plane.z();
  };
  SafeRegion& region = out->region;
  region.normal_W = Eigen::Vector3d(-plane.x(), -plane.y(), 1.0).normalized();
  const double half = 0.5 * map->resolution;
  const double xs[4] = {out->CellX(u0) - half, out->CellX(u1) + half, out->CellX(u1) + half,
                        out->CellX(u0) - half};
  const double ys[4] = {out->CellY(v0) - half, out->CellY(v0) - half, out->CellY(v1) + half,
                        out->CellY(v1) + half};
  for (int k = 0; k < 4; ++k) {
    region.vertices_W[static_cast<std::size_t>(k)] =
        Eigen::Vector3d(xs[k], ys[k], surface(xs[k], ys[k]));
  }
  // Each edge's half-space contains the normal; n x e points inward for a counter-clockwise
  // polygon seen from +n.
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& a = region.vertices_W[static_cast<std::size_t>(k)];
    const Eigen::Vector3d& b = region.vertices_W[static_cast<std::size_t>((k + 1) % 4)];
    const Eigen::Vector3d inward = region.normal_W.cross(b - a).normalized();
    region.A.row(k) = inward.transpose();
    region.b(k) = -inward.dot(a);
  }

  const bool own = best_u == c && best_v == c;
  const double x = own ? q.p_ref_W.x() : xc;
  const double y = own ? q.p_ref_W.y() : yc;
  out->p_W = Eigen::Vector3d(x, y, surface(x, y) + s.foot_radius_m / region.normal_W.z());
  out->has_region = true;
  out->status = AdaptStatus::kAdapted;
}

void AdaptAll(const ElevationMap* map, const VfaSettings& settings,
              std::span<const FootholdQuery> queries, std::chrono::nanoseconds now,
              std::span<FootholdAdaptation> out) {
  for (std::size_t k = 0; k < queries.size() && k < out.size(); ++k) {
    Adapt(map, settings, queries[k], now, &out[k]);
  }
}

}  // namespace surefoot::terrain
