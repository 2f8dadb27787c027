#include "model/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surefoot::model {
namespace {

// The triangle counter-clockwise (the order of the MPC's constraint rows, mpc/ocp/terms.cc),
// and its doubled area.
Triangle2 CounterClockwise(const Triangle2& t, double* doubled_area) {
  const double area2 = Cross2(t[1] - t[0], t[2] - t[0]);
  *doubled_area = std::abs(area2);
  if (area2 >= 0.0) return t;
  return {t[0], t[2], t[1]};
}

// Side lengths opposite each vertex and their sum: the incentre is their weighted mean.
struct Sides {
  double a, b, c, perimeter;
};
Sides SidesOf(const Triangle2& t) {
  const double a = (t[1] - t[2]).norm();
  const double b = (t[2] - t[0]).norm();
  const double c = (t[0] - t[1]).norm();
  return {a, b, c, a + b + c};
}

// The smallest edge distance of p (> 0 inside); no check for a degenerate triangle.
double MarginOf(const Triangle2& counter_clockwise, const Eigen::Vector2d& p) {
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) {
    // Left of a counter-clockwise edge is inside.
    margin = std::min(margin,
                      CalcEdgeDistance(counter_clockwise[i], counter_clockwise[(i + 1) % 3], p));
  }
  return margin;
}

Eigen::Vector2d NearestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = b - a;
  const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return a + s * d;
}

}  // namespace

double CalcSupportMargin(const Triangle2& triangle, const Eigen::Vector2d& p) {
  double area2 = 0.0;
  const Triangle2 t = CounterClockwise(triangle, &area2);
  if (area2 < 2e-9) return -std::numeric_limits<double>::infinity();
  return MarginOf(t, p);
}

double CalcInradius(const Triangle2& triangle) {
  const Sides s = SidesOf(triangle);
  const double area2 = std::abs(Cross2(triangle[1] - triangle[0], triangle[2] - triangle[0]));
  return s.perimeter > 0.0 ? area2 / s.perimeter : 0.0;
}

Eigen::Vector2d CalcNearestPointWithMargin(const Triangle2& triangle, const Eigen::Vector2d& p,
                                           double margin) {
  const Sides s = SidesOf(triangle);
  const double area2 = std::abs(Cross2(triangle[1] - triangle[0], triangle[2] - triangle[0]));
  if (s.perimeter < 1e-9 || area2 < 1e-12) return p;
  const Eigen::Vector2d incentre =
      (s.a * triangle[0] + s.b * triangle[1] + s.c * triangle[2]) / s.perimeter;
  const double r = area2 / s.perimeter;
  if (margin >= r) return incentre;
  // The points of margin >= m form the triangle shrunk about the incentre by (r - m) / r.
  const double scale = (r - std::max(0.0, margin)) / r;
  Triangle2 shrunk;
  for (std::size_t i = 0; i < 3; ++i) shrunk[i] = incentre + scale * (triangle[i] - incentre);
  // Similar to the triangle, so not degenerate either.
  double unused = 0.0;
  if (MarginOf(CounterClockwise(shrunk, &unused), p) >= 0.0) return p;
  Eigen::Vector2d best = NearestOnSegment(shrunk[0], shrunk[1], p);
  for (std::size_t i = 1; i < 3; ++i) {
    const Eigen::Vector2d candidate = NearestOnSegment(shrunk[i], shrunk[(i + 1) % 3], p);
    if ((candidate - p).squaredNorm() < (best - p).squaredNorm()) best = candidate;
  }
  return best;
}

}  // namespace surefoot::model
