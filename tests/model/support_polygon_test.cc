// The support triangle: margins, the inscribed radius and the nearest point with a margin.

#include <array>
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

// ---- load shares and the load-limited nearest point ----

TEST(SupportPolygonTest, LoadSharesAreTheBarycentricCoordinates) {
  const Eigen::Vector2d centroid = (kTriangle[0] + kTriangle[1] + kTriangle[2]) / 3.0;
  for (const double share : CalcLoadShares(kTriangle, centroid)) EXPECT_NEAR(share, 1.0 / 3.0, 1e-12);
  const std::array<double, 3> at_vertex = CalcLoadShares(kTriangle, kTriangle[1]);
  EXPECT_NEAR(at_vertex[0], 0.0, 1e-12);
  EXPECT_NEAR(at_vertex[1], 1.0, 1e-12);
  EXPECT_NEAR(at_vertex[2], 0.0, 1e-12);
  // The same with the vertices in the other order, and outside: a negative share.
  const Triangle2 clockwise{kTriangle[0], kTriangle[2], kTriangle[1]};
  const std::array<double, 3> outside = CalcLoadShares(clockwise, Eigen::Vector2d(0.3, 0.0));
  EXPECT_NEAR(outside[0] + outside[1] + outside[2], 1.0, 1e-12);
  EXPECT_LT(outside[1], 0.0);  // beyond the edge opposite kTriangle[2] = clockwise[1]
  EXPECT_TRUE(std::isnan(CalcLoadShares({kTriangle[0], kTriangle[0], kTriangle[1]}, centroid)[0]));
}

TEST(SupportPolygonTest, WithoutLoadLimitsTheNearestPointIsTheOneWithTheMargin) {
  const double inf = std::numeric_limits<double>::infinity();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> coordinate(-0.4, 0.4);
  for (int trial = 0; trial < 200; ++trial) {
    const Triangle2 t{Eigen::Vector2d(coordinate(rng), coordinate(rng)),
                      Eigen::Vector2d(coordinate(rng), coordinate(rng)),
                      Eigen::Vector2d(coordinate(rng), coordinate(rng))};
    if (CalcInradius(t) < 0.03) continue;
    const Eigen::Vector2d p(coordinate(rng), coordinate(rng));
    Eigen::Vector2d nearest;
    ASSERT_TRUE(CalcNearestPointWithLoadLimits(t, p, 0.02, 200.0, {inf, inf, inf}, &nearest));
    EXPECT_LT((nearest - CalcNearestPointWithMargin(t, p, 0.02)).norm(), 1e-9) << trial;
  }
}

// Against a brute-force search of a fine grid: the point meets the margin and every load limit,
// and no grid point that does is nearer to p (beyond the grid's resolution).
TEST(SupportPolygonTest, LoadLimitedPointMeetsEveryLimitAndIsTheNearestThatDoes) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> coordinate(-0.4, 0.4);
  std::uniform_real_distribution<double> limit(40.0, 160.0);
  constexpr double kWeight = 211.0;
  constexpr double kMargin = 0.03;
  int feasible_cases = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Triangle2 t{Eigen::Vector2d(coordinate(rng), coordinate(rng)),
                      Eigen::Vector2d(coordinate(rng), coordinate(rng)),
                      Eigen::Vector2d(coordinate(rng), coordinate(rng))};
    if (CalcInradius(t) < 0.06) continue;
    const Eigen::Vector2d p(coordinate(rng), coordinate(rng));
    const std::array<double, 3> max_load{limit(rng), limit(rng), limit(rng)};
    auto meets = [&](const Eigen::Vector2d& x, double tolerance) {
      if (CalcSupportMargin(t, x) < kMargin - tolerance) return false;
      const std::array<double, 3> shares = CalcLoadShares(t, x);
      for (std::size_t k = 0; k < 3; ++k) {
        if (kWeight * shares[k] > max_load[k] + tolerance * 1e4) return false;
      }
      return true;
    };
    double grid_best = std::numeric_limits<double>::infinity();
    constexpr double kStep = 0.002;
    for (double x = -0.4; x <= 0.4; x += kStep) {
      for (double y = -0.4; y <= 0.4; y += kStep) {
        const Eigen::Vector2d g(x, y);
        if (meets(g, 0.0)) grid_best = std::min(grid_best, (g - p).norm());
      }
    }
    Eigen::Vector2d nearest;
    const bool found = CalcNearestPointWithLoadLimits(t, p, kMargin, kWeight, max_load, &nearest);
    if (!std::isfinite(grid_best)) {
      EXPECT_FALSE(found) << trial;
      continue;
    }
    ++feasible_cases;
    ASSERT_TRUE(found) << trial;
    EXPECT_TRUE(meets(nearest, 1e-9)) << trial;
    EXPECT_LE((nearest - p).norm(), grid_best + 1e-9) << trial;
    EXPECT_GE((nearest - p).norm(), grid_best - 2.0 * kStep) << trial;
  }
  EXPECT_GE(feasible_cases, 10);
}

TEST(SupportPolygonTest, LimitsThatCannotCarryTheWeightAreReportedAndTheMarginPointGiven) {
  Eigen::Vector2d nearest;
  const Eigen::Vector2d p(0.3, 0.0);
  EXPECT_FALSE(
      CalcNearestPointWithLoadLimits(kTriangle, p, 0.02, 211.0, {60.0, 60.0, 60.0}, &nearest));
  EXPECT_LT((nearest - CalcNearestPointWithMargin(kTriangle, p, 0.02)).norm(), 1e-12);
}

TEST(SupportPolygonTest, ALoadLimitMovesTheCoMAwayFromThatFoot) {
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d p = kTriangle[0];  // the CoM wants to lean onto foot 0
  Eigen::Vector2d free_point, limited_point;
  ASSERT_TRUE(CalcNearestPointWithLoadLimits(kTriangle, p, 0.02, 211.0, {inf, inf, inf}, &free_point));
  ASSERT_TRUE(
      CalcNearestPointWithLoadLimits(kTriangle, p, 0.02, 211.0, {90.0, inf, inf}, &limited_point));
  EXPECT_GT(211.0 * CalcLoadShares(kTriangle, free_point)[0], 90.0);
  EXPECT_NEAR(211.0 * CalcLoadShares(kTriangle, limited_point)[0], 90.0, 1e-6);
}

TEST(SupportPolygonTest, LeastOverloadIsTheSmallestCommonFactorOnTheLimits) {
  const Eigen::Vector2d p(0.3, 0.0);
  const Eigen::Vector2d centroid = (kTriangle[0] + kTriangle[1] + kTriangle[2]) / 3.0;
  Eigen::Vector2d nearest;
  // 3 x 60 N cannot carry 211 N: at best every foot carries a third, 211 / 180 of its limit.
  const double overload = CalcNearestPointWithLeastOverload(kTriangle, p, 0.02, 211.0,
                                                            {60.0, 60.0, 60.0}, 8.0, &nearest);
  EXPECT_NEAR(overload, 211.0 / 180.0, 1e-6);
  EXPECT_LT((nearest - centroid).norm(), 1e-4);
  // Not even 1.1 times the limits: +inf and the margin point.
  EXPECT_TRUE(std::isinf(CalcNearestPointWithLeastOverload(kTriangle, p, 0.02, 211.0,
                                                           {60.0, 60.0, 60.0}, 1.1, &nearest)));
  EXPECT_LT((nearest - CalcNearestPointWithMargin(kTriangle, p, 0.02)).norm(), 1e-12);
  // Limits that can be met: 1 and the load-limited point.
  Eigen::Vector2d limited;
  ASSERT_TRUE(CalcNearestPointWithLoadLimits(kTriangle, p, 0.02, 211.0, {90.0, 150.0, 150.0},
                                             &limited));
  EXPECT_EQ(CalcNearestPointWithLeastOverload(kTriangle, p, 0.02, 211.0, {90.0, 150.0, 150.0}, 8.0,
                                              &nearest),
            1.0);
  EXPECT_LT((nearest - limited).norm(), 1e-12);
}

}  // namespace
}  // namespace surefoot::model
