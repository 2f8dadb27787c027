// The run judge (sim/run_judge.h) on ground truths written by hand: each fall cause starts with
// its time and detail, resting is told from an impact, falls are counted per fallen stretch, and
// trappings and leg-part contacts become episodes with the merge gap.

#include "sim/run_judge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace surefoot::sim {
namespace {

constexpr double kCycle = 0.004;   // s, the 250 Hz control cycle
constexpr double kWeight = 245.0;  // N, about the Aliengo's m g
constexpr double kStanding = 0.40; // m, base over the terrain

// A judge fed `cycles` cycles from `*time` on with `truth` at base height `height`.
void Feed(RunJudge* judge, double* time, int cycles, const RobotTruth& truth,
          double height = kStanding) {
  for (int i = 0; i < cycles; ++i) {
    *time += kCycle;
    judge->Observe(*time, kCycle, truth, height);
  }
}

TEST(RunJudgeTest, AnUprightRobotAtStandingHeightHasNotFallen) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  double t = 0.0;
  Feed(&judge, &t, 500, RobotTruth{});
  EXPECT_FALSE(judge.fallen());
  EXPECT_EQ(judge.falls(), 0);
  EXPECT_TRUE(judge.fall_events().empty());
}

TEST(RunJudgeTest, BaseBelowTheFallHeightIsAFallByHeightAtThatCycle) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  double t = 0.0;
  Feed(&judge, &t, 10, RobotTruth{});
  Feed(&judge, &t, 3, RobotTruth{}, 0.12);
  ASSERT_EQ(judge.fall_events().size(), 1u);
  EXPECT_NEAR(judge.fall_events()[0].time_s, 11 * kCycle, 1e-12);
  EXPECT_EQ(judge.fall_events()[0].cause, "height");
  EXPECT_EQ(judge.fall_events()[0].detail, "base 0.120 m over the terrain (limit 0.150 m)");
  EXPECT_TRUE(judge.fallen());
  EXPECT_EQ(judge.falls(), 1);
}

TEST(RunJudgeTest, TiltPastTheLimitIsAFallByTilt) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  RobotTruth on_its_side;
  on_its_side.X_WB.linear() = Eigen::AngleAxisd(65.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX())
                                  .toRotationMatrix();
  RobotTruth leaning = on_its_side;
  leaning.X_WB.linear() = Eigen::AngleAxisd(55.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY())
                              .toRotationMatrix();
  double t = 0.0;
  Feed(&judge, &t, 50, leaning);
  EXPECT_FALSE(judge.fallen());
  Feed(&judge, &t, 1, on_its_side);
  ASSERT_EQ(judge.fall_events().size(), 1u);
  EXPECT_EQ(judge.fall_events()[0].cause, "tilt");
  EXPECT_EQ(judge.fall_events()[0].detail, "trunk tilted 65.0 deg from vertical (limit 60.0 deg)");
}

TEST(RunJudgeTest, TrunkCarryingPartOfTheWeightRestsAfterTheFilterTime) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  RobotTruth resting;
  resting.f_WTrunk = Eigen::Vector3d(5.0, 0.0, kWeight / 3.0);  // a third of the weight
  double t = 0.0;
  // It crosses a fifth of the weight after 0.25 s ln(1 / (1 - 0.6)) = 0.229 s (57 cycles).
  Feed(&judge, &t, 56, resting);
  EXPECT_FALSE(judge.fallen()) << judge.trunk_rest_force_n();
  Feed(&judge, &t, 2, resting);
  ASSERT_TRUE(judge.fallen()) << judge.trunk_rest_force_n();
  ASSERT_EQ(judge.fall_events().size(), 1u);
  EXPECT_EQ(judge.fall_events()[0].cause, "trunk_on_terrain");
  EXPECT_NEAR(judge.fall_events()[0].time_s, 0.229, 0.005);
  EXPECT_EQ(judge.fall_events()[0].detail, "trunk carries 20 % of the weight (limit 20 %)");
}

TEST(RunJudgeTest, ATrunkImpactIsNotAFall) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  RobotTruth impact;
  impact.f_WTrunk = Eigen::Vector3d(0.0, 0.0, 2.0 * kWeight);  // twice the weight for 20 ms
  double t = 0.0;
  Feed(&judge, &t, 5, impact);
  Feed(&judge, &t, 200, RobotTruth{});
  EXPECT_TRUE(judge.fall_events().empty());
  EXPECT_EQ(judge.falls(), 0);
}

TEST(RunJudgeTest, AThighRestingOnTheTerrainIsAFallNamingTheLeg) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  RobotTruth resting;
  resting.f_WPart[2][static_cast<std::size_t>(LegPart::kThigh)] =
      Eigen::Vector3d(0.0, 0.0, 0.5 * kWeight);
  resting.part_contacts[2][static_cast<std::size_t>(LegPart::kThigh)] = 2;
  // The same force pulling the thigh down (a contact can only push; a negative z is not support).
  RobotTruth pulled = resting;
  pulled.f_WPart[2][static_cast<std::size_t>(LegPart::kThigh)].z() = -0.5 * kWeight;
  double t = 0.0;
  Feed(&judge, &t, 250, pulled);
  EXPECT_FALSE(judge.fallen());
  Feed(&judge, &t, 250, resting);
  ASSERT_EQ(judge.fall_events().size(), 1u);
  EXPECT_EQ(judge.fall_events()[0].cause, "thigh_on_terrain");
  EXPECT_EQ(judge.fall_events()[0].detail.rfind("RR thigh carries ", 0), 0u)
      << judge.fall_events()[0].detail;
}

TEST(RunJudgeTest, EachCauseStartsOnceAndFallsCountFallenStretches) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  double t = 0.0;
  Feed(&judge, &t, 10, RobotTruth{}, 0.10);  // fallen
  Feed(&judge, &t, 10, RobotTruth{});        // up again
  RobotTruth tilted;
  tilted.X_WB.linear() =
      Eigen::AngleAxisd(80.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Feed(&judge, &t, 10, tilted, 0.10);  // both causes start in one cycle
  EXPECT_EQ(judge.falls(), 2);
  ASSERT_EQ(judge.fall_events().size(), 3u);
  EXPECT_EQ(judge.fall_events()[0].cause, "height");
  EXPECT_EQ(judge.fall_events()[1].cause, "height");
  EXPECT_EQ(judge.fall_events()[2].cause, "tilt");
  EXPECT_DOUBLE_EQ(judge.fall_events()[1].time_s, judge.fall_events()[2].time_s);
}

TEST(RunJudgeTest, TrappingsAreEpisodesMergedAcrossShortGaps) {
  EvaluationConfig config;
  config.trap_min_force_n = 2.0;
  config.episode_merge_gap_s = 0.1;
  RunJudge judge(config, kWeight);
  RobotTruth trapped;
  trapped.plank_on_leg[1] = PlankOnLeg{5, LegPart::kCalf, 30.0};
  RobotTruth grazed = trapped;
  grazed.plank_on_leg[1].force_n = 1.5;  // below the limit
  RobotTruth other_plank = trapped;
  other_plank.plank_on_leg[1].plank = 7;
  double t = 0.0;
  Feed(&judge, &t, 20, grazed);
  EXPECT_TRUE(judge.trap_episodes().empty());
  Feed(&judge, &t, 10, trapped);      // from 0.084 s
  Feed(&judge, &t, 20, RobotTruth{}); // 0.08 s free: merged
  Feed(&judge, &t, 10, trapped);      // to 0.240 s
  ASSERT_EQ(judge.trap_episodes().size(), 1u);
  EXPECT_NEAR(judge.trap_episodes()[0].start_s, 0.084, 1e-9);
  EXPECT_NEAR(judge.trap_episodes()[0].end_s, 0.240, 1e-9);
  Feed(&judge, &t, 30, RobotTruth{}); // 0.12 s free: a new episode follows
  Feed(&judge, &t, 5, trapped);
  Feed(&judge, &t, 5, other_plank);   // another plank: another episode
  ASSERT_EQ(judge.trap_episodes().size(), 3u);
  EXPECT_EQ(judge.trap_episodes()[0].leg, 1);
  EXPECT_EQ(judge.trap_episodes()[0].plank, 5);
  EXPECT_EQ(judge.trap_episodes()[0].part, LegPart::kCalf);
  EXPECT_DOUBLE_EQ(judge.trap_episodes()[0].max_force_n, 30.0);
  EXPECT_EQ(judge.trap_episodes()[2].plank, 7);
  EXPECT_EQ(judge.legs_trapped(), 1);
  EXPECT_FALSE(judge.fallen());  // a trapped leg alone is not a fall
}

TEST(RunJudgeTest, LegPartContactsRecordFirstTimeDurationAndEpisodes) {
  RunJudge judge(EvaluationConfig{}, kWeight);
  RobotTruth touching;
  touching.part_contacts[0][static_cast<std::size_t>(LegPart::kCalf)] = 3;
  touching.f_WPart[0][static_cast<std::size_t>(LegPart::kCalf)] = Eigen::Vector3d(3.0, 0.0, 4.0);
  double t = 0.0;
  Feed(&judge, &t, 5, RobotTruth{});
  Feed(&judge, &t, 25, touching);
  Feed(&judge, &t, 50, RobotTruth{});  // 0.2 s apart: two episodes
  Feed(&judge, &t, 25, touching);
  const PartContactRecord& calf = judge.part_contacts()[0][static_cast<std::size_t>(LegPart::kCalf)];
  EXPECT_NEAR(calf.first_s, 6 * kCycle, 1e-12);
  EXPECT_NEAR(calf.contact_s, 50 * kCycle, 1e-12);
  EXPECT_EQ(calf.episodes, 2);
  EXPECT_DOUBLE_EQ(calf.max_force_n, 5.0);
  const PartContactRecord& thigh = judge.part_contacts()[0][static_cast<std::size_t>(LegPart::kThigh)];
  EXPECT_LT(thigh.first_s, 0.0);
  EXPECT_EQ(thigh.episodes, 0);
}

}  // namespace
}  // namespace surefoot::sim
