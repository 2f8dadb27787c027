// Proves that ContactForceEstimator::Update and ContactDetector::Update allocate nothing. The
// estimator's source is compiled into this executable with EIGEN_RUNTIME_NO_MALLOC and assertions
// on (see CMakeLists.txt); a counting operator new catches every other allocation.

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "estimation/contact_estimator.h"

#include "tests/testing/counting_new.h"

namespace surefoot::estimation {
namespace {

TEST(ContactEstimatorNoAllocTest, UpdatesAllocateNothing) {
  const model::RobotModel model = model::RobotModel::LoadFromFile(
      std::filesystem::path(SUREFOOT_SOURCE_DIR) / "config/aliengo.urdf");
  ContactForceEstimator estimator(model);
  ContactDetector detector{config::EstimationConfig{}};
  model::Configuration config;
  config.q = model::NominalStanceJoints();
  const model::Vector18 v = model::Vector18::Zero();
  // Torques of a robot standing on 60 N per foot: tau = h - J^T f.
  model::RobotData data(model);
  model::Vector12 tau =
      model::CalcNonlinearEffects(model, config, v, model::kGravity_W, &data).tail<12>();
  for (int leg = 0; leg < 4; ++leg) {
    const model::Matrix3 J = model::CalcLegJacobian(model, leg, config.q.segment<3>(3 * leg));
    tau.segment<3>(3 * leg) -= J.transpose() * model::Vector3(0.0, 0.0, 60.0);
  }
  std::array<double, 4> normal{};
  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int cycle = 0; cycle < 20; ++cycle) {
    estimator.Update(config, v, tau);
    for (int leg = 0; leg < 4; ++leg) normal[leg] = estimator.leg(leg).normal_force;
    detector.Update(normal);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(detector.in_contact(leg)) << leg;  // real work done
}

}  // namespace
}  // namespace surefoot::estimation
