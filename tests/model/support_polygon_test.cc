// The support triangle: margins, the inscribed radius and the nearest point with a margin.

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "model/support_polygon.h"

namespace surefoot::model {
namespace {

// A right triangle with legs 0.48 (x) and 0.26 (y): the three feet other than FR.
const Triangle2 kTriangle{Eigen::Vector2d(0.24, 0.13), Eigen::Vector2d(-0.24, -0.13),
                          Eigen::Vector2d(-0.24, 0.13)};

TEST(SupportPolygonTest, MarginIsTheDistanceToTheNearestEdgeInsideAndNegativeOutside) {
  EXPECT_NEAR(CalcSupportMargin(kTriangle, Eigen::Vector2d(-0.20, 0.10)), 0.03, 1e-12);
  EXPECT_NEAR(CalcSupportMargin(kTriangle, Eigen::Vector2d(-0.30, 0.0)), -0.06, 1e-12);
  // The vertex order does not matter.
  const Triangle2 clockwise{kTriangle[0], kTriangle[2], kTriangle[1]};
  EXPECT_NEAR(CalcSupportMargin(clockwise, Eigen::Vector2d(-0.20, 0.10)), 0.03, 1e-12);
}

TEST(SupportPolygonTest, DegenerateTriangleHasNoInside) {
  const Triangle2 line{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.2, 0.0)};
  EXPECT_EQ(CalcSupportMargin(line, Eigen::Vector2d(0.1, 0.0)), -std::numeric_limits<double>::infinity());
}

TEST(SupportPolygonTest, NearestPointWithMarginHasExactlyThatMargin) {
  const Eigen::Vector2d origin(0.0, 0.0);  // on the hypotenuse
  const Eigen::Vector2d target = CalcNearestPointWithMargin(kTriangle, origin, 0.05);
  EXPECT_NEAR(CalcSupportMargin(kTriangle, target), 0.05, 1e-9);
  // Nearest: straight in along the hypotenuse's inward normal.
  EXPECT_NEAR((target - origin).norm(), 0.05, 1e-9);
}

TEST(SupportPolygonTest, PointAlreadyInsideWithTheMarginStays) {
  const Eigen::Vector2d p(-0.15, 0.06);
  ASSERT_GT(CalcSupportMargin(kTriangle, p), 0.05);
  EXPECT_EQ(CalcNearestPointWithMargin(kTriangle, p, 0.05), p);
}

TEST(SupportPolygonTest, MarginBeyondTheInradiusGivesTheIncentre) {
  const double r = CalcInradius(kTriangle);
  const Eigen::Vector2d center = CalcNearestPointWithMargin(kTriangle, Eigen::Vector2d(1.0, 1.0), 2.0 * r);
  EXPECT_NEAR(CalcSupportMargin(kTriangle, center), r, 1e-12);
}

TEST(SupportPolygonTest, EdgeDistanceIsPositiveLeftOfTheEdge) {
  const Eigen::Vector2d a(0.0, 0.0), b(2.0, 0.0);
  EXPECT_DOUBLE_EQ(CalcEdgeDistance(a, b, Eigen::Vector2d(0.5, 0.3)), 0.3);
  EXPECT_DOUBLE_EQ(CalcEdgeDistance(b, a, Eigen::Vector2d(0.5, 0.3)), -0.3);
  EXPECT_TRUE(IsCounterClockwise(kTriangle[0], kTriangle[2], kTriangle[1]));
  EXPECT_FALSE(IsCounterClockwise(kTriangle[0], kTriangle[1], kTriangle[2]));
}

TEST(SupportPolygonTest, DegenerateTriangleLeavesThePointWhereItIs) {
  const Triangle2 line{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.2, 0.0)};
  const Eigen::Vector2d p(0.05, 0.3);
  EXPECT_EQ(CalcNearestPointWithMargin(line, p, 0.02), p);
  EXPECT_EQ(CalcInradius(line), 0.0);
}

// Random triangles and points (seeded): the nearest point has the margin (or is the incentre),
// moves p no further than needed (no vertex of the shrunk triangle is nearer), and stays put
// where p already has it.
TEST(SupportPolygonTest, NearestPointWithMarginOnRandomTriangles) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> coordinate(-0.4, 0.4);
  std::uniform_real_distribution<double> share(0.0, 1.2);
  const auto random_point = [&] { return Eigen::Vector2d(coordinate(rng), coordinate(rng)); };
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Triangle2 t{random_point(), random_point(), random_point()};
    const double r = CalcInradius(t);
    if (r < 0.01) continue;
    ++checked;
    const double margin = share(rng) * r;
    const Eigen::Vector2d p = random_point();
    const Eigen::Vector2d q = CalcNearestPointWithMargin(t, p, margin);
    const double q_margin = CalcSupportMargin(t, q);
    if (margin >= r) {
      EXPECT_NEAR(q_margin, r, 1e-9) << trial;
      continue;
    }
    EXPECT_GE(q_margin, margin - 1e-9) << trial;
    if (CalcSupportMargin(t, p) >= margin) {
      EXPECT_EQ(q, p) << trial;
    } else {
      EXPECT_NEAR(q_margin, margin, 1e-9) << trial;  // on the shrunk triangle's boundary
      // The shrunk triangle's vertices have the margin too; none is nearer than q.
      const double a = (t[1] - t[2]).norm();
      const double b = (t[2] - t[0]).norm();
      const double c = (t[0] - t[1]).norm();
      const Eigen::Vector2d incentre = (a * t[0] + b * t[1] + c * t[2]) / (a + b + c);
      for (const Eigen::Vector2d& v : t) {
        const Eigen::Vector2d shrunk = incentre + (r - margin) / r * (v - incentre);
        EXPECT_LE((q - p).norm(), (shrunk - p).norm() + 1e-12) << trial;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace surefoot::model
