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

std::array<double, 3> CalcLoadShares(const Triangle2& triangle, const Eigen::Vector2d& p) {
  const double area2 = Cross2(triangle[1] - triangle[0], triangle[2] - triangle[0]);
  if (std::abs(area2) < 1e-12) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }
  std::array<double, 3> shares{};
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d& b = triangle[(k + 1) % 3];
    const Eigen::Vector2d& c = triangle[(k + 2) % 3];
    shares[k] = Cross2(c - b, p - b) / area2;  // signed area (p, b, c) over that of (a, b, c)
  }
  return shares;
}

bool CalcNearestPointWithLoadLimits(const Triangle2& triangle, const Eigen::Vector2d& p,
                                    double margin, double weight,
                                    const std::array<double, 3>& max_load,
                                    Eigen::Vector2d* nearest) {
  *nearest = CalcNearestPointWithMargin(triangle, p, margin);
  double area2 = 0.0;
  const Triangle2 t = CounterClockwise(triangle, &area2);
  if (area2 < 1e-12 || !(weight > 0.0)) return false;
  const bool reversed = Cross2(triangle[1] - triangle[0], triangle[2] - triangle[0]) < 0.0;
  // Each constraint as n.x >= d with n a unit normal. For the edge opposite vertex k (b -> c,
  // counter-clockwise, inside on its left): distance = n.x - n.b with n its inward normal;
  // margin: distance >= margin; load: distance <= height_k x max_load_k / weight.
  std::array<Eigen::Vector2d, 6> normals;
  std::array<double, 6> offsets{};
  int rows = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d& b = t[(k + 1) % 3];
    const Eigen::Vector2d& c = t[(k + 2) % 3];
    const Eigen::Vector2d edge = c - b;
    const Eigen::Vector2d inward = Eigen::Vector2d(-edge.y(), edge.x()) / edge.norm();
    const double height = inward.dot(t[k] - b);
    normals[static_cast<std::size_t>(rows)] = inward;
    offsets[static_cast<std::size_t>(rows++)] = inward.dot(b) + std::max(0.0, margin);
    // The limit of the foot at t[k]: its index in the caller's order.
    const std::size_t foot = reversed && k != 0 ? 3 - k : k;
    const double limit = max_load[foot];
    if (std::isfinite(limit)) {
      normals[static_cast<std::size_t>(rows)] = -inward;
      offsets[static_cast<std::size_t>(rows++)] = -(inward.dot(b) + height * limit / weight);
    }
  }
  constexpr double kTolerance = 1e-9;
  auto feasible = [&](const Eigen::Vector2d& x) {
    for (int i = 0; i < rows; ++i) {
      const auto r = static_cast<std::size_t>(i);
      if (normals[r].dot(x) < offsets[r] - kTolerance) return false;
    }
    return true;
  };
  if (feasible(p)) {
    *nearest = p;
    return true;
  }
  bool found = false;
  Eigen::Vector2d best = p;
  auto consider = [&](const Eigen::Vector2d& x) {
    if (!x.allFinite() || !feasible(x)) return;
    if (!found || (x - p).squaredNorm() < (best - p).squaredNorm()) best = x;
    found = true;
  };
  for (int i = 0; i < rows; ++i) {
    const auto r = static_cast<std::size_t>(i);
    consider(p + (offsets[r] - normals[r].dot(p)) * normals[r]);  // onto line i
    for (int j = i + 1; j < rows; ++j) {
      const auto q = static_cast<std::size_t>(j);
      const double det = Cross2(normals[r], normals[q]);
      if (std::abs(det) < 1e-12) continue;  // parallel lines
      // Solve [n_i; n_j] x = [d_i; d_j].
      const Eigen::Vector2d x((offsets[r] * normals[q].y() - offsets[q] * normals[r].y()) / det,
                              (normals[r].x() * offsets[q] - normals[q].x() * offsets[r]) / det);
      consider(x);
    }
  }
  if (found) *nearest = best;
  return found;
}

double CalcNearestPointWithLeastOverload(const Triangle2& triangle, const Eigen::Vector2d& p,
                                         double margin, double weight,
                                         const std::array<double, 3>& max_load, double max_factor,
                                         Eigen::Vector2d* nearest) {
  if (CalcNearestPointWithLoadLimits(triangle, p, margin, weight, max_load, nearest)) return 1.0;
  auto scaled = [&max_load](double factor) {
    std::array<double, 3> limits{};
    for (std::size_t i = 0; i < 3; ++i) limits[i] = factor * max_load[i];
    return limits;
  };
  Eigen::Vector2d best;
  if (!(max_factor > 1.0) ||
      !CalcNearestPointWithLoadLimits(triangle, p, margin, weight, scaled(max_factor), &best)) {
    return std::numeric_limits<double>::infinity();  // *nearest: the margin point
  }
  double lo = 1.0;
  double hi = max_factor;
  Eigen::Vector2d candidate;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (CalcNearestPointWithLoadLimits(triangle, p, margin, weight, scaled(mid), &candidate)) {
      hi = mid;
      best = candidate;
    } else {
      lo = mid;
    }
  }
  *nearest = best;
  return hi;
}

}  // namespace surefoot::model
