// Once RobotModel and RobotData exist, no model algorithm allocates: Eigen's run-time malloc check
// is armed and every global operator new is counted (this binary replaces them).

#define EIGEN_RUNTIME_NO_MALLOC
#include <Eigen/Core>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "tests/model/model_test_util.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace surefoot::model {
namespace {

// Counts allocations over a scope with Eigen's malloc check armed.
class AllocationWatch {
 public:
  AllocationWatch() : start_(g_allocations.load()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~AllocationWatch() { Eigen::internal::set_is_malloc_allowed(true); }
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

TEST(NoAllocationTest, TheCounterSeesAnAllocation) {
  AllocationWatch watch;
  std::vector<int> v(16);
  EXPECT_GE(watch.count(), 1);
}

TEST(NoAllocationTest, NoAlgorithmAllocates) {
  const RobotModel& model = testing::Aliengo();
  RobotData data(model);
  std::mt19937 rng(99);
  const Configuration config = testing::RandomConfiguration(model, rng);
  const Vector18 v = testing::RandomVector18(rng);
  const Vector18 vdot = testing::RandomVector18(rng);
  double sink = 0.0;

  AllocationWatch watch;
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
  const long allocations = watch.count();

  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace surefoot::model
