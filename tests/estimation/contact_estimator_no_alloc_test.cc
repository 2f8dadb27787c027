// Proves that the Estimator's contact-force path (CalcContactJacobians, CalcContactForces) and
// ContactDetector::Update allocate nothing. Their sources are compiled into this executable with
// EIGEN_RUNTIME_NO_MALLOC and assertions on (see CMakeLists.txt); a counting operator new catches
// every other allocation.

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "estimation/contact_estimator.h"
#include "estimation/contact_jacobians.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/counting_new.h"

namespace surefoot::estimation {
namespace {

TEST(ContactEstimatorNoAllocTest, UpdatesAllocateNothing) {
  const model::RobotModel& model = surefoot::testing::Aliengo();
  ContactDetector detector{config::EstimationConfig{}};
  model::Configuration config;
  config.q = model::NominalStanceJoints();
  const model::Vector18 v = model::Vector18::Zero();
  // Torques of a robot standing on 60 N per foot: tau = h - J^T f.
  model::RobotData data(model);
  const model::Vector18 h = model::CalcNonlinearEffects(model, config, v, model::kGravity_W, &data);
  model::Vector12 tau = h.tail<12>();
  for (int leg = 0; leg < 4; ++leg) {
    const model::Matrix3 J = model::CalcLegJacobian(model, leg, config.q.segment<3>(3 * leg));
    tau.segment<3>(3 * leg) -= J.transpose() * model::Vector3(0.0, 0.0, 60.0);
  }
  model::CalcForwardKinematics(model, config, &data);
  model::CalcFootJacobians(model, config, &data);
  std::array<model::Matrix3x18, model::kNumLegs> J_WC;
  LegContactForces forces;
  std::array<double, 4> normal{};
  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int cycle = 0; cycle < 20; ++cycle) {
    CalcContactJacobians(model, data, model::Vector3::UnitZ(), &J_WC);
    CalcContactForces(J_WC, config.X_WB.linear(), tau, h, model::Vector3::UnitZ(), &forces);
    for (int leg = 0; leg < 4; ++leg) normal[leg] = forces[leg].normal_force;
    detector.Update(normal);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(detector.in_contact(leg)) << leg;  // real work done
}

}  // namespace
}  // namespace surefoot::estimation
