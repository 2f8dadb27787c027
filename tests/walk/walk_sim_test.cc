// The crawl in the simulator: stand-up, the WBC's stand, then the MPC (CrawlWalker at 100 Hz,
// each solution applied one MPC period late) tracked by the WBC (250 Hz) on flat ground. The
// figures are printed; the bounds are the outcome asserted.

#include <cmath>
#include <array>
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
  double max_touchdown_height = 0.0;  // |z| of the landed foot against its lift-off, m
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
    fig.max_touchdown_height =
        std::max(fig.max_touchdown_height, std::abs(s.p_true_touchdown.z() - s.p_true_liftoff.z()));
    ++fig.steps;
  }
  fig.trunk_contacts = rig.truth().trunk_contacts;
  std::printf("strides (end to end):");
  for (double d : fig.stride_displacement) std::printf(" %.1f mm", 1e3 * d);
  std::printf("; stand to stand %.1f mm (estimated %.1f mm), lateral %.1f mm; max height error "
              "%.1f mm, max tilt %.3f rad, min CoM margin %.1f mm, %d steps, max step error %.1f mm (height %.1f mm)\n",
              1e3 * fig.total_displacement, 1e3 * fig.estimated_displacement,
              1e3 * fig.total_lateral, 1e3 * fig.max_height_error, fig.max_tilt,
              1e3 * fig.min_com_margin, fig.steps, 1e3 * fig.max_step_error, 1e3 * fig.max_touchdown_height);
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
  EXPECT_LT(fig.max_touchdown_height, 0.01);
  EXPECT_EQ(fig.trunk_contacts, 0);
  EXPECT_EQ(walk.unusable(), 0);
}

TEST(WalkSimTest, CrawlsDiagonallyTwoStrides) {
  WalkRig walk(72);
  const WalkFigures fig = WalkStrides(&walk, Eigen::Vector2d(1.0, 1.0).normalized(), 2);
  const double target = walk.controller_config().gait.target_distance_m;
  for (double d : fig.stride_displacement) EXPECT_NEAR(d, target, 0.03);
  EXPECT_NEAR(fig.total_displacement, 2 * target, 0.05);
  EXPECT_LT(std::abs(fig.total_lateral), 0.03);
  EXPECT_LT(fig.max_height_error, 0.03);
  EXPECT_LT(fig.max_tilt, 0.1);
  EXPECT_GT(fig.min_com_margin, 0.02);
  EXPECT_EQ(fig.steps, 8);
  EXPECT_LT(fig.max_step_error, 0.03);
  EXPECT_EQ(fig.trunk_contacts, 0);
  EXPECT_EQ(walk.unusable(), 0);
}

TEST(WalkSimTest, CrawlsSidewaysTwoStrides) {
  WalkRig walk(73);
  const WalkFigures fig = WalkStrides(&walk, Eigen::Vector2d(0.0, 1.0), 2);
  const double target = walk.controller_config().gait.target_distance_m;
  for (double d : fig.stride_displacement) EXPECT_NEAR(d, target, 0.03);
  EXPECT_NEAR(fig.total_displacement, 2 * target, 0.05);
  EXPECT_LT(std::abs(fig.total_lateral), 0.03);
  EXPECT_LT(fig.max_height_error, 0.03);
  EXPECT_LT(fig.max_tilt, 0.1);
  EXPECT_GT(fig.min_com_margin, 0.02);
  EXPECT_EQ(fig.steps, 8);
  EXPECT_LT(fig.max_step_error, 0.03);
  EXPECT_EQ(fig.trunk_contacts, 0);
  EXPECT_EQ(walk.unusable(), 0);
}

// As the daemon does it: the walk begins from the WBC's stand on a cold solver (no standing
// plan, no warm-up); two strides, the second one measured end to end.
TEST(WalkSimTest, StartsFromTheWbcStandOnAColdSolver) {
  WalkRig walk(75);
  auto& rig = walk.rig();
  walk.StartWalkingCold(Eigen::Vector2d(1.0, 0.0));
  const double z0 = rig.truth().X_WB.translation().z();
  double max_height_error = 0.0, max_tilt = 0.0, min_margin = 1.0;
  const auto track = [&] {
    max_height_error = std::max(max_height_error, std::abs(rig.truth().X_WB.translation().z() - z0));
    const model::Vector3 rpy = wbc::testing::RollPitchYaw(rig.truth().X_WB.linear());
    max_tilt = std::max({max_tilt, std::abs(rpy.x()), std::abs(rpy.y())});
    min_margin = std::min(min_margin, walk.SwingComMargin());
  };
  const double stride_s = walk.controller_config().gait.stride_duration_s;
  walk.Run(stride_s, track);
  const double end_first = rig.truth().X_WB.translation().x();
  walk.Run(stride_s, track);
  const double second = rig.truth().X_WB.translation().x() - end_first;
  std::printf("cold start: second stride %.1f mm, max height error %.1f mm, max tilt %.3f rad, "
              "min CoM margin %.1f mm\n", 1e3 * second, 1e3 * max_height_error, max_tilt,
              1e3 * min_margin);
  walk.PrintSolveTimes();
  EXPECT_NEAR(second, walk.controller_config().gait.target_distance_m, 0.03);
  EXPECT_LT(max_height_error, 0.03);
  EXPECT_LT(max_tilt, 0.1);
  EXPECT_GT(min_margin, 0.02);
  EXPECT_EQ(rig.truth().trunk_contacts, 0);
  EXPECT_EQ(walk.unusable(), 0);
}

// Stop in the middle of the first swing: that foot lands where planned, no other foot lifts, and
// the robot ends standing still on four loaded feet with the CoM inside them.
TEST(WalkSimTest, StopFinishesTheSwingInProgressThenStands) {
  WalkRig walk(74);
  auto& rig = walk.rig();
  walk.StartTracking(1.0);
  const std::array<model::Vector3, 4> feet_before = rig.truth().p_WF;
  const estimation::EstimatedState& est = rig.controller().estimate();
  walk.walker().Walk(testing::Seconds(est.stamp), wbc::CalcCentroidalState(walk.model(), est),
                     Eigen::Vector2d(1.0, 0.0));
  const double slot = walk.controller_config().gait.stride_duration_s / 4.0;
  walk.Run(0.75 * slot);  // the first leg swings over the second half of its slot
  const int first = walk.walker().settings().first_leg;
  ASSERT_FALSE(walk.applied().plan.schedule.ContactsAt(testing::Seconds(rig.world().time()))
                   [static_cast<std::size_t>(first)]);
  walk.walker().Stop();
  walk.Run(3.0);
  EXPECT_FALSE(walk.walker().walking());
  ASSERT_EQ(walk.swings().size(), 1u);
  EXPECT_TRUE(walk.swings()[0].landed);
  EXPECT_LT(walk.swings()[0].StepError(), 0.03);
  for (int leg = 0; leg < 4; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (leg != first) {
      EXPECT_LT((rig.truth().p_WF[l] - feet_before[l]).norm(), 0.01) << "leg " << leg;
    }
    EXPECT_GT(rig.truth().f_WF[l].z(), 0.1 * rig.weight()) << "leg " << leg;
  }
  // The CoM well inside the four feet: distance to the edges of their quadrilateral, taken
  // around it (FR, FL, RL, RR; convex for any stance of the crawl).
  const model::Vector3 com = rig.TrueCom();
  const std::array<int, 4> around{0, 1, 3, 2};
  double margin = 1.0;
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = rig.truth().p_WF[static_cast<std::size_t>(around[k])].head<2>();
    const Eigen::Vector2d b = rig.truth().p_WF[static_cast<std::size_t>(around[(k + 1) % 4])].head<2>();
    const Eigen::Vector2d e = b - a;
    const Eigen::Vector2d w = com.head<2>() - a;
    margin = std::min(margin, (e.x() * w.y() - e.y() * w.x()) / e.norm());
  }
  std::printf("stopped: CoM margin %.1f mm, speed %.1f mm/s\n", 1e3 * margin,
              1e3 * rig.truth().v_WB.norm());
  EXPECT_GT(margin, 0.03);
  EXPECT_LT(rig.truth().v_WB.norm(), 0.02);
  EXPECT_EQ(rig.truth().trunk_contacts, 0);
}

}  // namespace
}  // namespace surefoot::walk
