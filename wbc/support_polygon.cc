#include "wbc/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surefoot::wbc {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The triangle counter-clockwise, and its doubled signed area (> 0).
Triangle2 CounterClockwise(const Triangle2& t, double* doubled_area) {
  const double area2 = Cross(t[1] - t[0], t[2] - t[0]);
  *doubled_area = std::abs(area2);
  if (area2 >= 0.0) return t;
  return {t[0], t[2], t[1]};
}

Eigen::Vector2d Incenter(const Triangle2& t) {
  const double a = (t[1] - t[2]).norm();
  const double b = (t[2] - t[0]).norm();
  const double c = (t[0] - t[1]).norm();
  return (a * t[0] + b * t[1] + c * t[2]) / (a + b + c);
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
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& a = t[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& b = t[static_cast<std::size_t>((i + 1) % 3)];
    // Left of a counter-clockwise edge is inside.
    margin = std::min(margin, Cross(b - a, p - a) / (b - a).norm());
  }
  return margin;
}

double CalcInradius(const Triangle2& triangle) {
  double area2 = 0.0;
  CounterClockwise(triangle, &area2);
  const double perimeter = (triangle[0] - triangle[1]).norm() + (triangle[1] - triangle[2]).norm() +
                           (triangle[2] - triangle[0]).norm();
  return perimeter > 0.0 ? area2 / perimeter : 0.0;
}

Eigen::Vector2d CalcNearestPointWithMargin(const Triangle2& triangle, const Eigen::Vector2d& p,
                                           double margin) {
  const double r = CalcInradius(triangle);
  const Eigen::Vector2d center = Incenter(triangle);
  if (margin >= r) return center;
  // The points of margin >= m form the triangle shrunk about the incentre by (r - m) / r.
  const double scale = (r - std::max(0.0, margin)) / r;
  Triangle2 shrunk;
  for (std::size_t i = 0; i < 3; ++i) shrunk[i] = center + scale * (triangle[i] - center);
  if (CalcSupportMargin(shrunk, p) >= 0.0) return p;
  Eigen::Vector2d best = NearestOnSegment(shrunk[0], shrunk[1], p);
  for (std::size_t i = 1; i < 3; ++i) {
    const Eigen::Vector2d candidate = NearestOnSegment(shrunk[i], shrunk[(i + 1) % 3], p);
    if ((candidate - p).squaredNorm() < (best - p).squaredNorm()) best = candidate;
  }
  return best;
}

}  // namespace surefoot::wbc
