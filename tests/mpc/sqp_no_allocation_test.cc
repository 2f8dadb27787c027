// Solve allocates nothing after construction. Every heap allocation of the process is counted:
// global operator new (replaced below, standard C++) and, outside sanitizer builds, glibc's malloc
// family (replaced in this executable, which glibc supports), because Eigen allocates with malloc
// and not through operator new.

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "mpc/ocp/problem.h"
#include "mpc/sqp/sqp_solver.h"
#include "mpc_test_util.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  *p = __libc_memalign(a, n);
  return *p == nullptr ? 12 : 0;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace surefoot::mpc {
namespace {

// The crawl's problem from the nominal stance, 10 cm ahead.
OptimalControlProblem CrawlProblem(const config::MpcConfig& mpc, const StateVector& x) {
  OptimalControlProblem problem = MakeLocomotionProblem(testing::AliengoCentroidal(), mpc);
  config::GaitConfig gait;
  CrawlRequest request;
  request.base_displacement_B = Vector3(0.1, 0.0, 0.0);
  problem.plan = MakeCrawlPlan(testing::AliengoCentroidal(), x, 0.0, gait, request);
  return problem;
}

// 40 closed-loop calls from x, counting allocations: every call usable, none allocates.
void ExpectClosedLoopAllocatesNothing(SqpSolver& solver, StateVector x) {
  g_news = 0;
  g_mallocs = 0;
  g_counting = true;
  int usable = 0;
  for (int i = 0; i < 40; ++i) {
    const double t = 0.05 * i;
    usable += IsUsable(solver.Solve(t, x)) ? 1 : 0;
    x = solver.policy().CalcState(t + 0.05);
  }
  g_counting = false;
  EXPECT_EQ(usable, 40);
  EXPECT_EQ(g_news.load(), 0);
  EXPECT_EQ(g_mallocs.load(), 0);
}

TEST(SqpNoAllocationTest, SolveAllocatesNothingAfterConstruction) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  const StateVector x = testing::NominalStandingState();
  OptimalControlProblem problem = CrawlProblem(mpc, x);
  // FR probes: support polygon from its lift-off, a probing force after its touch-down.
  problem.plan.probing.leg = 0;
  problem.plan.probing.support_polygon_begin = 0.5;
  problem.plan.probing.support_polygon_end = 1.5;
  problem.plan.probing.forces[0] = {1.0, 1.5, Vector3(0.0, 0.0, 80.0)};
  problem.plan.probing.num_forces = 1;
  SqpSettings settings;
  settings.iterations = 2;
  SqpSolver solver(problem, mpc, settings);
  // Closed loop through the swing, the probing stance and the next leg's swing; the line search
  // back-tracks on some of these calls.
  ExpectClosedLoopAllocatesNothing(solver, x);
}

// With a worker thread linearising half the stages: the pool's hand-off allocates nothing either.
TEST(SqpNoAllocationTest, SolveWithTwoThreadsAllocatesNothingAfterConstruction) {
  const config::MpcConfig mpc = testing::TestMpcConfig();
  const StateVector x = testing::NominalStandingState();
  OptimalControlProblem problem = CrawlProblem(mpc, x);
  SqpSettings settings;
  settings.iterations = 2;
  settings.threads = 2;
  SqpSolver solver(problem, mpc, settings);
  ExpectClosedLoopAllocatesNothing(solver, x);
}

TEST(SqpNoAllocationTest, TheCounterSeesEigenHeapAllocations) {
  g_counting = true;
  Eigen::MatrixXd m(30, 30);
  m.setZero();
  g_counting = false;
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  EXPECT_GE(g_mallocs.load(), 1);
#else
  GTEST_SKIP() << "malloc is the sanitizer's in this build; only operator new is counted";
#endif
}

}  // namespace
}  // namespace surefoot::mpc
