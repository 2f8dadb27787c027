// The crawl in the simulator: stand-up, the WBC's stand, then the MPC (CrawlWalker at 100 Hz,
// each solution applied one MPC period late) tracked by the WBC (250 Hz) on flat ground. The
// figures are printed; the bounds are the outcome asserted.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/walk/walk_rig.h"

namespace surefoot::walk {
namespace {

using testing::WalkRig;

struct WalkFigures {
  std::vector<double> stride_displacement;  // along the direction, between stride ends, m
  double total_displacement = 0.0;  // along the direction, stand before to stand after, m
  double total_lateral = 0.0;       // across the direction, stand before to stand after, m
  double estimated_displacement = 0.0;  // the same in the estimator's frame, m
  double max_height_error = 0.0;    // |z - z_start|, m
  double max_tilt = 0.0;            // roll or pitch, rad
  double min_com_margin = 1.0;      // true CoM in the true support triangle during swings, m
  double max_step_error = 0.0;      // true step against the planned one, m
  int steps = 0;
  int trunk_contacts = 0;
};

// Walks `strides` strides in `direction` (base heading frame) from the stand, stops, and stands
// for 2 s.
WalkFigures WalkStrides(WalkRig* walk, const Eigen::Vector2d& direction, int strides) {
  WalkFigures fig;
  auto& rig = walk->rig();
  walk->StartTracking(1.0);
  const double stride_s = walk->controller_config().gait.stride_duration_s;
  const double z0 = rig.truth().X_WB.translation().z();
  const double yaw0 = wbc::testing::RollPitchYaw(rig.truth().X_WB.linear()).z();
  const Eigen::Vector2d d_W = Eigen::Rotation2Dd(yaw0) * direction.normalized();
  const Eigen::Vector2d n_W(-d_W.y(), d_W.x());
  const estimation::EstimatedState& est = rig.controller().estimate();
  const Eigen::Vector2d start = rig.truth().X_WB.translation().head<2>();
  const Eigen::Vector2d start_estimated = est.base.X_WB.translation().head<2>();
  walk->walker().Walk(testing::Seconds(est.stamp), wbc::CalcCentroidalState(walk->model(), est),
                      direction);
  const auto track = [&] {
    fig.max_height_error = std::max(fig.max_height_error, std::abs(rig.truth().X_WB.translation().z() - z0));
    const model::Vector3 rpy = wbc::testing::RollPitchYaw(rig.truth().X_WB.linear());
    fig.max_tilt = std::max({fig.max_tilt, std::abs(rpy.x()), std::abs(rpy.y())});
    fig.min_com_margin = std::min(fig.min_com_margin, walk->SwingComMargin());
  };
  Eigen::Vector2d previous_end = Eigen::Vector2d::Zero();
  for (int k = 0; k < strides; ++k) {
    walk->Run(stride_s, track);
    // Stride ends are at the same phase of the crawl: their differences are whole strides.
    const Eigen::Vector2d end = rig.truth().X_WB.translation().head<2>();
    if (k > 0) fig.stride_displacement.push_back((end - previous_end).dot(d_W));
    previous_end = end;
  }
  walk->walker().Stop();
  walk->Run(2.0, track);
  EXPECT_FALSE(walk->walker().walking());
  const Eigen::Vector2d total = rig.truth().X_WB.translation().head<2>() - start;
  fig.total_displacement = total.dot(d_W);
  fig.total_lateral = total.dot(n_W);
  fig.estimated_displacement = (est.base.X_WB.translation().head<2>() - start_estimated).dot(d_W);
  for (const testing::SwingRecord& s : walk->swings()) {
    if (!s.landed) continue;
    fig.max_step_error = std::max(fig.max_step_error, s.StepError());
    ++fig.steps;
  }
  fig.trunk_contacts = rig.truth().trunk_contacts;
  std::printf("strides (end to end):");
  for (double d : fig.stride_displacement) std::printf(" %.1f mm", 1e3 * d);
  std::printf("; stand to stand %.1f mm (estimated %.1f mm), lateral %.1f mm; max height error "
              "%.1f mm, max tilt %.3f rad, min CoM margin %.1f mm, %d steps, max step error %.1f mm\n",
              1e3 * fig.total_displacement, 1e3 * fig.estimated_displacement,
              1e3 * fig.total_lateral, 1e3 * fig.max_height_error, fig.max_tilt,
              1e3 * fig.min_com_margin, fig.steps, 1e3 * fig.max_step_error);
  walk->PrintSolveTimes();
  return fig;
}

TEST(WalkSimTest, CrawlsForwardThreeStridesOfTenCentimetres) {
  WalkRig walk(71);
  const WalkFigures fig = WalkStrides(&walk, Eigen::Vector2d(1.0, 0.0), 3);
  const double target = walk.controller_config().gait.target_distance_m;
  for (double d : fig.stride_displacement) EXPECT_NEAR(d, target, 0.03);
  EXPECT_NEAR(fig.total_displacement, 3 * target, 0.05);
  EXPECT_LT(std::abs(fig.total_lateral), 0.03);
  EXPECT_LT(fig.max_height_error, 0.03);
  EXPECT_LT(fig.max_tilt, 0.1);
  EXPECT_GT(fig.min_com_margin, 0.02);
  EXPECT_EQ(fig.steps, 12);
  EXPECT_LT(fig.max_step_error, 0.03);
  EXPECT_EQ(fig.trunk_contacts, 0);
  EXPECT_EQ(walk.unusable(), 0);
}

}  // namespace
}  // namespace surefoot::walk
