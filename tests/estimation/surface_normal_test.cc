// SurfaceNormalEstimator: the plane through the latest foot contacts.

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "estimation/surface_normal.h"

namespace surefoot::estimation {
namespace {

TEST(SurfaceNormalTest, FitsTheTiltedPlaneThroughFourFeet) {
  const model::Vector3 n = model::Vector3(0.2, -0.1, 1.0).normalized();
  const model::Vector3 t1 = n.unitOrthogonal();
  const model::Vector3 t2 = n.cross(t1);
  const model::Vector3 origin(0.3, -0.2, 0.05);
  SurfaceNormalEstimator surface;
  surface.Reset();
  const double corners[4][2] = {{0.24, -0.13}, {0.24, 0.13}, {-0.24, -0.13}, {-0.24, 0.13}};
  for (int leg = 0; leg < 4; ++leg) {
    surface.SetContact(leg, origin + corners[leg][0] * t1 + corners[leg][1] * t2);
  }
  surface.Update();
  EXPECT_LT((surface.normal_W() - n).norm(), 1e-9);
  EXPECT_NEAR((surface.point_W() - origin).dot(n), 0.0, 1e-12);
}

TEST(SurfaceNormalTest, KeepsTheNormalWhenTheContactsAreCollinear) {
  SurfaceNormalEstimator surface;
  const model::Vector3 start = model::Vector3(0.0, 0.1, 1.0).normalized();
  surface.Reset(start);
  for (int leg = 0; leg < 3; ++leg) surface.SetContact(leg, model::Vector3(0.1 * leg, 0.0, 0.02 * leg));
  surface.Update();
  EXPECT_LT((surface.normal_W() - start).norm(), 1e-12);
}

TEST(SurfaceNormalTest, NeedsThreeContacts) {
  SurfaceNormalEstimator surface;
  surface.Reset();
  surface.SetContact(0, model::Vector3(0.2, 0.1, 0.0));
  surface.SetContact(1, model::Vector3(-0.2, 0.1, 0.1));
  surface.Update();
  EXPECT_EQ(surface.normal_W(), model::Vector3::UnitZ());
}

TEST(SurfaceNormalTest, RollAndPitchTiltTheBaseZAxisOntoTheNormal) {
  SurfaceNormalEstimator surface;
  surface.Reset(model::Vector3(-0.15, 0.25, 1.0));
  const double yaw = 0.7;
  const model::Vector3 rpy = surface.CalcRollPitchYaw(yaw);
  const model::Matrix3 R = (Eigen::AngleAxisd(rpy.z(), model::Vector3::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), model::Vector3::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), model::Vector3::UnitX()))
                               .toRotationMatrix();
  EXPECT_LT((R.col(2) - surface.normal_W()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(rpy.z(), yaw);
}

}  // namespace
}  // namespace surefoot::estimation
