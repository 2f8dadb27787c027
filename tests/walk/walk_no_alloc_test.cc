// The MPC thread's and the rt thread's walking calls allocate nothing: CrawlWalker's Stand, Walk,
// Step (across a stride boundary, where the next stride is planned) and Stop, copying its
// solution (as through a triple buffer), CalcCentroidalState and MakeTrackingReference. This
// binary compiles those sources with Eigen's malloc check (an assertion) and counts operator new.

#include <gtest/gtest.h>

#include "tests/testing/counting_new.h"
#include "mpc/walk/crawl_walker.h"
#include "tests/walk/walk_test_util.h"
#include "wbc/policy_reference.h"

namespace surefoot::walk {
namespace {

TEST(WalkNoAllocTest, StandWalkStepStopAndTheReferenceAllocateNothing) {
  const config::ControllerConfig& cfg = testing::ShippedConfig();
  const mpc::CentroidalModel& model = testing::AliengoCentroidal();
  mpc::CrawlWalker walker(model, cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Stand(0.0, x0);
  walker.WarmUp(0.0, x0, 2);
  mpc::MpcSolution buffer = walker.solution();
  wbc::WbcReference reference;
  estimation::EstimatedState est = testing::EstimateAt(x0);

  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  walker.Stand(0.0, x0);
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  mpc::StateVector x = x0;
  int usable = 0;
  for (int k = 0; k < 330; ++k) {  // 3.3 s: the next stride is planned at 2 s
    const double t = 0.01 * k;
    if (k == 300) walker.Stop();
    x = wbc::CalcCentroidalState(model, est);
    usable += mpc::IsUsable(walker.Step(t, x)) ? 1 : 0;
    buffer = walker.solution();
    wbc::MakeTrackingReference(model, buffer, t + 0.004, wbc::TrackingReferenceSettings{}, &est,
                               &reference);
    est = testing::EstimateAt(buffer.policy.CalcState(t + 0.01));
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_EQ(usable, 330);
  EXPECT_EQ(buffer.sequence, 332u);  // two warm-up iterations, then one per Step
}

}  // namespace
}  // namespace surefoot::walk
