// The support triangle: margins, the inscribed radius and the nearest point with a margin.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "wbc/support_polygon.h"

namespace surefoot::wbc {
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

}  // namespace
}  // namespace surefoot::wbc
