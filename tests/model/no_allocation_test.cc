// Once RobotModel and RobotData exist, no model algorithm allocates: Eigen's run-time malloc check
// is armed (the model's sources are compiled into this binary with EIGEN_RUNTIME_NO_MALLOC and
// assertions on, see CMakeLists.txt) and every global operator new is counted.

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/counting_new.h"

namespace surefoot::model {
namespace {

TEST(NoAllocationTest, TheCounterSeesAnAllocation) {
  NoAllocationScope watch;
  std::vector<int> v(16);
  EXPECT_GE(watch.news(), 1);
}

TEST(NoAllocationTest, NoAlgorithmAllocates) {
  const RobotModel& model = testing::Aliengo();
  RobotData data(model);
  std::mt19937 rng(99);
  const Configuration config = testing::RandomConfiguration(model, rng);
  const Vector18 v = testing::RandomVector18(rng);
  const Vector18 vdot = testing::RandomVector18(rng);
  double sink = 0.0;

  NoAllocationScope watch;
  CalcForwardKinematics(model, config, &data);
  CalcFootJacobians(model, config, &data);
  CalcMassMatrix(model, config, &data);
  sink += CalcInverseDynamics(model, config, v, vdot, kGravity_W, &data)[0];
  sink += CalcNonlinearEffects(model, config, v, kGravity_W, &data)[0];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    sink += CalcLegBiasTorques(model, config, v, kGravity_W, leg, &data)[0];
    const Vector3 q_leg = config.q.segment<3>(3 * leg);
    const Vector3 p_BF = CalcLegFootPosition(model, leg, q_leg);
    sink += CalcLegJacobian(model, leg, q_leg)(0, 0);
    Vector3 q_ik;
    sink += static_cast<double>(SolveLegInverseKinematics(model, leg, p_BF, &q_ik));
  }
  sink += CalcCenterOfMass(model, &data)[0];
  sink += CalcCentroidalMomentumMatrix(model, config, &data)(0, 0);
  sink += CalcKineticEnergy(model, config, v, &data);
  sink += CalcStandingHeight(model, NominalStanceJoints());
  const long allocations = watch.news();

  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace surefoot::model
