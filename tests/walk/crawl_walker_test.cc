// CrawlWalker on the centroidal model alone (the state follows the MPC's own policy, 100 Hz) and
// the policy reference for the WBC: validation, the rolling plan, the base shifts, Stop, and the
// conversions between the estimate, the policy and the WBC's reference.

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "mpc/ocp/terms.h"
#include "mpc/walk/crawl_walker.h"
#include "tests/walk/walk_test_util.h"
#include "wbc/policy_reference.h"

namespace surefoot::walk {
namespace {

using mpc::CrawlWalker;
using testing::AliengoCentroidal;
using testing::ShippedConfig;

std::string ConstructionError(const config::GaitConfig& gait, const mpc::CrawlWalkerSettings& s) {
  try {
    CrawlWalker walker(AliengoCentroidal(), ShippedConfig().mpc, gait, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CrawlWalkerTest, RejectsAZeroStrideNamingTheField) {
  config::GaitConfig gait = ShippedConfig().gait;
  gait.stride_duration_s = 0.0;
  EXPECT_EQ(ConstructionError(gait, {}),
            "GaitConfig.stride_duration_s = 0 is out of range (allowed: (0, 60])");
}

TEST(CrawlWalkerTest, RejectsASwingFractionOfOne) {
  mpc::CrawlWalkerSettings s;
  s.swing_fraction = 1.0;
  EXPECT_NE(ConstructionError(ShippedConfig().gait, s).find("CrawlWalkerSettings.swing_fraction = 1"),
            std::string::npos);
}

TEST(CrawlWalkerTest, RejectsABadMpcConfigNamingTheField) {
  config::MpcConfig mpc = ShippedConfig().mpc;
  mpc.sqp_iterations = 0;
  try {
    CrawlWalker walker(AliengoCentroidal(), mpc, ShippedConfig().gait);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sqp_iterations = 0"), std::string::npos) << e.what();
  }
}

// One swing seen in the published plans.
struct SeenSwing {
  int leg;
  double t_liftoff;
  double t_touchdown;
};

// Closed loop on the model: Steps at 100 Hz on [t_begin, t_end), the state following the policy.
// Calls `each` after every Step.
template <typename Each>
mpc::StateVector RunOnModel(CrawlWalker* walker, mpc::StateVector x, double t_begin, double t_end,
                            Each each) {
  const double dt = 0.01;
  for (int k = 0; t_begin + k * dt < t_end - 1e-9; ++k) {
    const double t = t_begin + k * dt;
    EXPECT_TRUE(mpc::IsUsable(walker->Step(t, x))) << "t = " << t;
    each(t);
    x = walker->solution().policy.CalcState(t + dt);
  }
  return x;
}

void Remember(const mpc::Plan& plan, std::vector<SeenSwing>* seen) {
  for (int i = 0; i < plan.schedule.num_swings(); ++i) {
    const mpc::SwingPhase& s = plan.schedule.swing(i);
    bool known = false;
    for (const SeenSwing& k : *seen) known = known || (k.leg == s.leg && std::abs(k.t_liftoff - s.t_liftoff) < 1e-9);
    if (!known) seen->push_back({s.leg, s.t_liftoff, s.t_touchdown});
  }
}

TEST(CrawlWalkerTest, StridesChainWithoutAPauseAndThePlanCoversTheHorizon) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Stand(0.0, x0);
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  walker.WarmUp(0.0, x0, 5);
  std::vector<SeenSwing> seen;
  double min_cover = 1e9;
  RunOnModel(&walker, x0, 0.0, 5.0, [&](double t) {
    const mpc::ModeSchedule& s = walker.solution().plan.schedule;
    ASSERT_GT(s.num_swings(), 0);
    min_cover = std::min(min_cover, s.swing(s.num_swings() - 1).t_touchdown - (t + cfg.mpc.horizon_s));
    Remember(walker.solution().plan, &seen);
  });
  EXPECT_GE(min_cover, 0.0) << "the plan ended inside the horizon";
  // Slots of stride / 4 = 1 s, each swinging its second half, in the crawl order from RL.
  ASSERT_GE(seen.size(), 8u);
  const std::array<int, 4> order = mpc::CrawlLegOrder(3);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(seen[i].leg, order[i % 4]) << "swing " << i;
    EXPECT_NEAR(seen[i].t_liftoff, 0.5 + static_cast<double>(i), 1e-9) << "swing " << i;
    EXPECT_NEAR(seen[i].t_touchdown, 1.0 + static_cast<double>(i), 1e-9) << "swing " << i;
  }
}

TEST(CrawlWalkerTest, BaseReferencePutsTheComInsideTheSupportTriangleDuringEverySwing) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  double min_margin = 1.0;
  int samples = 0;
  RunOnModel(&walker, x0, 0.0, 5.0, [&](double t) {
    const mpc::Plan& plan = walker.solution().plan;
    const mpc::ContactFlags c = plan.schedule.ContactsAt(t);
    for (int leg = 0; leg < 4; ++leg) {
      if (c[static_cast<std::size_t>(leg)]) continue;
      mpc::NodeParams p;
      plan.Sample(AliengoCentroidal(), t, &p);
      mpc::NodeKinematics kin;
      AliengoCentroidal().CalcKinematics(p.x_ref, mpc::InputVector::Zero(), false, &kin);
      // The triangle of the stance feet's references.
      for (int other = 0; other < 4; ++other) kin.p_WF[static_cast<std::size_t>(other)] = p.p_WF_ref[static_cast<std::size_t>(other)];
      min_margin = std::min(min_margin, mpc::CalcSupportPolygonDistance(kin, leg));
      ++samples;
    }
  });
  EXPECT_EQ(samples, 250);
  // The stance feet are referenced where the state has them, a few mm from where the stride
  // planned them.
  EXPECT_GT(min_margin, walker.settings().com_margin_m - 0.01);
}

TEST(CrawlWalkerTest, StopKeepsTheSwingInProgressAndNoLaterOne) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  mpc::StateVector x = RunOnModel(&walker, x0, 0.0, 1.75, [](double) {});  // in the 2nd swing
  EXPECT_TRUE(walker.walking());
  walker.Stop();
  std::vector<SeenSwing> seen;
  x = RunOnModel(&walker, x, 1.75, 3.0, [&](double) { Remember(walker.solution().plan, &seen); });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NEAR(seen[0].t_touchdown, 2.0, 1e-9);
  EXPECT_FALSE(walker.walking());
  EXPECT_EQ(walker.solution().plan.schedule.num_swings(), 0);
}

// After a stop's last touch-down the walk goes on for stop_shift_s while the base moves over the
// feet; only then is it finished (the daemon then stands the robot where the base is).
TEST(CrawlWalkerTest, AStopFinishesWithTheBaseOverTheFeet) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  mpc::StateVector x = RunOnModel(&walker, x0, 0.0, 1.75, [](double) {});  // RL landed, FL swings
  walker.Stop();
  const double t_stand = 2.0 + walker.settings().stop_shift_s;
  x = RunOnModel(&walker, x, 1.75, t_stand - 0.05, [&](double) {
    EXPECT_TRUE(walker.walking());
    EXPECT_FALSE(walker.solution().finished);
  });
  double t_finished = -1.0;
  const double t_end = t_stand + walker.settings().stop_shift_s + 0.05;
  x = RunOnModel(&walker, x, t_stand - 0.05, t_end, [&](double t) {
    if (t_finished < 0.0 && walker.solution().finished) t_finished = t;
  });
  EXPECT_FALSE(walker.walking());
  ASSERT_GE(t_finished, t_stand - 1e-9);
  // The base reference stands over the feet: the feet's centre less the nominal stance's; and
  // the base (the model following the MPC) is there within the tolerance.
  mpc::NodeParams p;
  walker.solution().plan.Sample(AliengoCentroidal(), t_end, &p);
  Eigen::Vector2d feet = Eigen::Vector2d::Zero();
  for (int leg = 0; leg < 4; ++leg) {
    feet += 0.25 * walker.solution().plan.FindFoothold(leg, t_end).head<2>();
  }
  EXPECT_LT((x.segment<2>(mpc::idx::kBasePosition) - p.x_ref.segment<2>(mpc::idx::kBasePosition)).norm(),
            walker.settings().stop_tolerance_m)
      << "finished at " << t_finished << " s";
  mpc::NodeKinematics kin;
  AliengoCentroidal().CalcKinematics(x0, mpc::InputVector::Zero(), false, &kin);
  Eigen::Vector2d feet0 = Eigen::Vector2d::Zero();
  for (int leg = 0; leg < 4; ++leg) feet0 += 0.25 * kin.p_WF[static_cast<std::size_t>(leg)].head<2>();
  // The base less the feet's centre, standing at the nominal pose.
  const Eigen::Vector2d offset0 = x0.segment<2>(mpc::idx::kBasePosition) - feet0;
  EXPECT_LT((p.x_ref.segment<2>(mpc::idx::kBasePosition) - feet - offset0).norm(), 0.005);
}

// A new direction while walking applies from the next stride planned: each foot's touch-down
// target in the second stride is the target distance to the left of its first-stride one.
TEST(CrawlWalkerTest, ANewDirectionTurnsTheNextStride) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  mpc::StateVector x = RunOnModel(&walker, x0, 0.0, 1.0, [](double) {});
  walker.Walk(1.0, x, Eigen::Vector2d(0.0, 2.0));  // normalised
  // Touch-down targets by leg, first stride (lift-off before 4 s) and second.
  std::array<std::array<mpc::Vector3, 4>, 2> target{};
  std::array<std::array<bool, 4>, 2> seen{};
  RunOnModel(&walker, x, 1.0, 3.0, [&](double) {
    const mpc::Plan& plan = walker.solution().plan;
    for (int i = 0; i < plan.schedule.num_swings(); ++i) {
      const mpc::SwingPhase& s = plan.schedule.swing(i);
      const std::size_t stride = s.t_liftoff < 4.0 ? 0 : 1;
      target[stride][static_cast<std::size_t>(s.leg)] = plan.touchdowns[static_cast<std::size_t>(i)].p_WF;
      seen[stride][static_cast<std::size_t>(s.leg)] = true;
    }
  });
  const double d = cfg.gait.target_distance_m;
  for (std::size_t leg = 0; leg < 3; ++leg) {  // RL (3) swung before the turn was asked for
    ASSERT_TRUE(seen[0][leg] && seen[1][leg]) << "leg " << leg;
    const mpc::Vector3 step = target[1][leg] - target[0][leg];
    EXPECT_NEAR(step.x(), 0.0, 1e-9) << "leg " << leg;
    EXPECT_NEAR(step.y(), d, 1e-9) << "leg " << leg;
  }
}

// A walk at half the gait's pace takes half-length steps in the same time; faster than the pace
// it keeps the pace; a speed that is not positive leaves the step as it was.
TEST(CrawlWalkerTest, TheSpeedSetsTheStepLengthUpToTheGaitsPace) {
  const config::ControllerConfig& cfg = ShippedConfig();
  const double pace = cfg.gait.target_distance_m / cfg.gait.stride_duration_s;
  auto first_stride_step = [&](double speed) {
    CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
    const mpc::StateVector x0 = testing::StandingState();
    walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0), speed);
    // Each leg's first touch-down target, x (the same start in each run).
    std::array<double, 4> step{};
    std::array<bool, 4> seen{};
    RunOnModel(&walker, x0, 0.0, 3.0, [&](double) {
      const mpc::Plan& plan = walker.solution().plan;
      for (int i = 0; i < plan.schedule.num_swings(); ++i) {
        const auto leg = static_cast<std::size_t>(plan.schedule.swing(i).leg);
        if (seen[leg] || plan.schedule.swing(i).t_liftoff >= cfg.gait.stride_duration_s) continue;
        step[leg] = plan.touchdowns[static_cast<std::size_t>(i)].p_WF.x();
        seen[leg] = true;
      }
    });
    EXPECT_TRUE(seen[3]);
    return std::make_pair(walker.step_length(), step[3]);
  };
  const auto [full, full_rl] = first_stride_step(pace);
  const auto [half, half_rl] = first_stride_step(0.5 * pace);
  const auto [fast, fast_rl] = first_stride_step(10.0 * pace);
  EXPECT_NEAR(full, cfg.gait.target_distance_m, 1e-12);
  EXPECT_NEAR(half, 0.5 * cfg.gait.target_distance_m, 1e-12);
  EXPECT_NEAR(fast, cfg.gait.target_distance_m, 1e-12);
  // RL's first foothold moves forward by the step (its nominal offset is the same in each).
  EXPECT_NEAR(full_rl - half_rl, 0.5 * cfg.gait.target_distance_m, 1e-9);
  EXPECT_NEAR(fast_rl, full_rl, 1e-9);
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  walker.Walk(0.0, testing::StandingState(), Eigen::Vector2d(1.0, 0.0), 0.5 * pace);
  walker.Walk(0.0, testing::StandingState(), Eigen::Vector2d(1.0, 0.0), 0.0);
  walker.Walk(0.0, testing::StandingState(), Eigen::Vector2d(1.0, 0.0), std::nan(""));
  EXPECT_NEAR(walker.step_length(), 0.5 * cfg.gait.target_distance_m, 1e-12);
}

// Walk again after a stop that finished while no Step ran (the daemon stands then): a new
// crawl from the current state, its first swing half a slot after the request.
TEST(CrawlWalkerTest, WalkAfterAFinishedStopStartsAfresh) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  mpc::StateVector x = RunOnModel(&walker, x0, 0.0, 0.8, [](double) {});
  walker.Stop();
  x = RunOnModel(&walker, x, 0.8, 0.99, [](double) {});  // the swing ends at 1.0, unseen
  walker.Walk(5.3, x, Eigen::Vector2d(1.0, 0.0));
  RunOnModel(&walker, x, 5.3, 5.4, [](double) {});
  EXPECT_TRUE(walker.walking());
  const mpc::ModeSchedule& s = walker.solution().plan.schedule;
  ASSERT_GT(s.num_swings(), 0);
  EXPECT_NEAR(s.swing(0).t_liftoff, 5.8, 1e-9);
  EXPECT_EQ(s.swing(0).leg, walker.settings().first_leg);
}

TEST(MakeTrackingReferenceTest, StandingReferenceHoldsThePoseAndSharesTheWeight) {
  const config::ControllerConfig& cfg = ShippedConfig();
  config::GaitConfig gait = cfg.gait;
  // The nominal height of the state's joints, so that the standing plan holds x0's height.
  gait.nominal_height_m = model::CalcStandingHeight(testing::AliengoModel(), model::NominalStanceJoints());
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, gait);
  const mpc::StateVector x0 = testing::StandingState(0.3, -0.2);
  walker.Stand(2.0, x0);
  walker.WarmUp(2.0, x0, 10);
  wbc::WbcReference r;
  wbc::MakeTrackingReference(AliengoCentroidal(), walker.solution(), 2.5, &r);
  EXPECT_LT((r.p_WB - x0.segment<3>(mpc::idx::kBasePosition)).norm(), 0.005);
  EXPECT_LT(r.v_WB.norm(), 0.01);
  double fz = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(r.stance[static_cast<std::size_t>(leg)]);
    fz += r.f_WF[static_cast<std::size_t>(leg)].z();
  }
  EXPECT_NEAR(fz, AliengoCentroidal().mass() * 9.81, 2.0);
  EXPECT_LT(r.a_WB.norm(), 0.1);
}

TEST(MakeTrackingReferenceTest, SwingFootFollowsThePlansSplineAndHasNoForce) {
  const config::ControllerConfig& cfg = ShippedConfig();
  CrawlWalker walker(AliengoCentroidal(), cfg.mpc, cfg.gait);
  const mpc::StateVector x0 = testing::StandingState();
  walker.Walk(0.0, x0, Eigen::Vector2d(1.0, 0.0));
  RunOnModel(&walker, x0, 0.0, 0.71, [](double) {});
  const double t = 0.75;  // the first leg (RL) is half-way through its swing
  const mpc::MpcSolution& sol = walker.solution();
  wbc::WbcReference r;
  wbc::MakeTrackingReference(AliengoCentroidal(), sol, t, &r);
  EXPECT_FALSE(r.stance[3]);
  EXPECT_EQ(r.f_WF[3].norm(), 0.0);
  mpc::NodeParams p;
  sol.plan.Sample(AliengoCentroidal(), t, &p);
  EXPECT_LT((r.p_WF[3] - p.p_WF_ref[3]).norm(), 1e-9);
  EXPECT_LT((r.v_WF[3] - p.v_WF_ref[3]).norm(), 1e-9);
  // Apex: the foot is the step height above its lift-off.
  EXPECT_NEAR(r.p_WF[3].z() - sol.plan.p_WF_initial[3].z(), cfg.gait.step_height_m, 1e-3);
  const mpc::InputVector u = sol.policy.CalcInput(t);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_TRUE(r.stance[static_cast<std::size_t>(leg)]);
    EXPECT_LT((r.f_WF[static_cast<std::size_t>(leg)] - u.segment<3>(mpc::idx::Force(leg))).norm(), 1e-9);
  }
}

TEST(CalcCentroidalStateTest, RoundTripsTheBaseTwistThroughTheCentroidalModel) {
  mpc::StateVector x = testing::StandingState(0.1, 0.2);
  x.segment<3>(mpc::idx::kBaseEuler) = mpc::Vector3(0.4, -0.05, 0.08);  // yaw, pitch, roll
  const model::Vector3 v_WB(0.2, -0.1, 0.05);
  const model::Vector3 w_WB(0.1, 0.3, -0.2);
  const mpc::StateVector xc =
      wbc::CalcCentroidalState(AliengoCentroidal(), testing::EstimateAt(x, v_WB, w_WB));
  EXPECT_LT((xc.segment<6>(mpc::idx::kBasePosition) - x.segment<6>(mpc::idx::kBasePosition)).norm(), 1e-12);
  EXPECT_LT((xc.segment<12>(mpc::idx::kJoints) - x.segment<12>(mpc::idx::kJoints)).norm(), 0.0 + 1e-15);
  // The model's kinematics give back the base twist: at the nominal joints its inertia is the
  // centroidal momentum matrix's.
  mpc::NodeKinematics kin;
  AliengoCentroidal().CalcKinematics(xc, mpc::InputVector::Zero(), false, &kin);
  EXPECT_LT((kin.w_WB - w_WB).norm(), 1e-6);
  EXPECT_LT((kin.p_dot - v_WB).norm(), 1e-6);
}

}  // namespace
}  // namespace surefoot::walk
