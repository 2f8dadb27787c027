#pragma once
/// @file
/// The support triangle of three stance feet in the horizontal plane (x, y of W): how far a
/// point (the CoM's projection) lies inside it, and the point nearest to a given one that lies at
/// least a margin inside. The one home of this geometry: the MPC's support-polygon constraint
/// (mpc/ocp/terms.h), the crawl walker's base shift (mpc/walk/crawl_walker.h), the three-leg
/// stance (wbc/balance_modes.h) and the scenario runner's CoM-margin metric (sim/) all use it.
/// Pure functions, real-time safe (no allocation, nothing thrown).

#include <array>

#include <Eigen/Core>

namespace surefoot::model {

using Triangle2 = std::array<Eigen::Vector2d, 3>;

/// z of the cross product of two horizontal vectors, a.x b.y - a.y b.x.
inline double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Whether a, b, c run counter-clockwise seen from above (+z); a degenerate triangle counts as
/// counter-clockwise.
inline bool IsCounterClockwise(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& c) {
  return Cross2(b - a, c - a) >= 0.0;
}

/// Signed distance (m) of `p` from the line through `a` and `b`: positive to the left of a -> b,
/// which is inside a counter-clockwise polygon. Precondition: a != b.
inline double CalcEdgeDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& p) {
  return Cross2(b - a, p - a) / (b - a).norm();
}

/// Signed distance (m) of `p` from the triangle's boundary: positive inside (the distance to the
/// nearest edge line), negative outside. Vertex order does not matter; a degenerate triangle
/// (area below 1e-9 m^2) gives -infinity.
double CalcSupportMargin(const Triangle2& triangle, const Eigen::Vector2d& p);

/// Radius of the triangle's inscribed circle, m: the largest margin any point can have (0 for a
/// triangle without perimeter).
double CalcInradius(const Triangle2& triangle);

/// The point nearest to `p` whose margin is at least `margin` (m, >= 0): the smallest shift of
/// `p` that gives the margin. If `margin` reaches the inradius, the incentre (the point of
/// largest margin); for a degenerate triangle (perimeter below 1e-9 m or doubled area below
/// 1e-12 m^2, nothing to shift into) `p` itself.
Eigen::Vector2d CalcNearestPointWithMargin(const Triangle2& triangle, const Eigen::Vector2d& p,
                                           double margin);

/// The share of a weight standing still on the three feet that vertex k carries when the CoM
/// projects to `p` (quasi-static, vertical forces only): p's barycentric coordinate k, the
/// distance of p from the edge opposite k over that vertex's height. Sums to 1; negative outside.
/// A degenerate triangle gives NaN.
std::array<double, 3> CalcLoadShares(const Triangle2& triangle, const Eigen::Vector2d& p);

/// The point nearest to `p` that lies at least `margin` inside (m, >= 0) and where no foot carries
/// more than it may: weight x share_k <= max_load[k] (N; +infinity: no limit), weight in N. The
/// feasible points form a convex polygon bounded by the three margin lines and the three load
/// lines (each parallel to the edge opposite its foot); the nearest one is p, a projection of p on
/// one of those lines, or a corner of two. Returns false, and writes the point
/// CalcNearestPointWithMargin gives, when no point meets every limit (or the triangle is
/// degenerate). Real-time safe.
bool CalcNearestPointWithLoadLimits(const Triangle2& triangle, const Eigen::Vector2d& p,
                                    double margin, double weight,
                                    const std::array<double, 3>& max_load,
                                    Eigen::Vector2d* nearest);

/// As CalcNearestPointWithLoadLimits, and where no point meets every limit, the point that
/// overloads the feet least: the smallest common factor s on the limits (1 <= s <= max_factor,
/// bisection to 1e-8 of max_factor) for which a point meets s x max_load, and the nearest such
/// point. Returns s (1: every limit met), or +infinity when not even max_factor x max_load can be
/// met (`nearest` is then the point CalcNearestPointWithMargin gives). Real-time safe.
double CalcNearestPointWithLeastOverload(const Triangle2& triangle, const Eigen::Vector2d& p,
                                         double margin, double weight,
                                         const std::array<double, 3>& max_load, double max_factor,
                                         Eigen::Vector2d* nearest);

}  // namespace surefoot::model
