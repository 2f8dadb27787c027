// Adapt and AdaptAll allocate nothing: the terrain library's sources are compiled into this test
// with Eigen's malloc check (an assertion, hence -UNDEBUG), and every operator new is counted
// (tests/testing/counting_new.h) while the VFA runs on maps with steps, holes, noise and unknown
// cells, for every status.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "terrain/vfa.h"
#include "tests/terrain/synthetic_maps.h"
#include "tests/testing/counting_new.h"

namespace surefoot::terrain {
namespace {

TEST(VfaNoAllocation, AdaptAllocatesNothing) {
  const auto rugged = testing::MakeMap(
      [](double x, double y) {
        if (x > 0.51 && x < 0.59) return 0.0;                                     // a gap
        if (std::abs(x - 0.2) < 0.03 && std::abs(y) < 0.03) return std::nan("");  // unseen
        return x < 0.30 ? 0.12 : 0.15;                                            // a step
      },
      -1.0, -1.0, 100, 100, testing::kSigma, testing::kSigma, 3);
  const auto empty = std::make_unique<ElevationMap>();
  const VfaSettings settings = testing::TestSettings();
  VfaSettings off = settings;
  off.enabled = false;
  std::array<FootholdQuery, 4> queries;
  for (int leg = 0; leg < 4; ++leg) {
    queries[static_cast<std::size_t>(leg)] =
        testing::QueryAt(leg < 2 ? 0.54 : 0.20, leg % 2 == 0 ? -0.13 : 0.13, 0.12, leg);
  }
  auto out = std::make_unique<std::array<FootholdAdaptation, 4>>();
  FootholdAdaptation one;

  Eigen::internal::set_is_malloc_allowed(false);
  const long before = g_news.load();
  for (int k = 0; k < 10; ++k) {
    AdaptAll(rugged.get(), settings, queries, testing::MapTime(), *out);
    Adapt(rugged.get(), settings, testing::QueryAt(5.0, 0.0, 0.0), testing::MapTime(), &one);
    Adapt(empty.get(), settings, queries[0], testing::MapTime(), &one);
    Adapt(nullptr, settings, queries[0], testing::MapTime(), &one);
    Adapt(rugged.get(), off, queries[0], testing::MapTime(), &one);
    Adapt(rugged.get(), settings, queries[0], testing::MapTime() + std::chrono::seconds(9), &one);
  }
  const long after = g_news.load();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ((*out)[0].status, AdaptStatus::kAdapted);  // the work really ran
  EXPECT_EQ(one.status, AdaptStatus::kMapTooOld);
}

}  // namespace
}  // namespace surefoot::terrain
