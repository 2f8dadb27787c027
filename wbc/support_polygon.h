#pragma once
/// @file
/// The support triangle of three stance feet in the horizontal plane (x, y of W): how far a
/// point lies inside it, and the point nearest to a given one that lies at least a margin inside
/// (where the three-leg stance puts the CoM before it lifts the fourth foot). Pure functions,
/// real-time safe.

#include <array>

#include <Eigen/Core>

namespace surefoot::wbc {

using Triangle2 = std::array<Eigen::Vector2d, 3>;

/// Signed distance (m) of `p` from the triangle's boundary: positive inside (the distance to the
/// nearest edge line), negative outside. Vertex order does not matter; a degenerate triangle
/// (area below 1e-9 m^2) gives -infinity.
double CalcSupportMargin(const Triangle2& triangle, const Eigen::Vector2d& p);

/// Radius of the triangle's inscribed circle, m: the largest margin any point can have.
double CalcInradius(const Triangle2& triangle);

/// The point nearest to `p` whose margin is at least `margin` (m, >= 0). If `margin` exceeds
/// the inradius, the incentre (the point of largest margin).
Eigen::Vector2d CalcNearestPointWithMargin(const Triangle2& triangle, const Eigen::Vector2d& p,
                                           double margin);

}  // namespace surefoot::wbc
