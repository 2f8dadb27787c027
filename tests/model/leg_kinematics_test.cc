// Analytic leg inverse kinematics against forward kinematics, and the nominal stance.

#include <random>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "tests/model/model_test_util.h"

namespace surefoot::model {
namespace {

using testing::Aliengo;

bool WithinLimits(const RobotModel& model, int leg, const Vector3& q_leg) {
  for (int j = 0; j < 3; ++j) {
    const JointLimits& limits = model.joint_limits(JointIndex(leg, j));
    if (q_leg[j] < limits.lower || q_leg[j] > limits.upper) return false;
  }
  return true;
}

// The IK's branch: in the hip frame the foot lies below the thigh joint.
bool FootBelowThighJoint(const RobotModel& model, int leg, const Vector3& q_leg) {
  const Isometry3 X_BHip = model.body(BodyIndex(leg, 0)).X_PJ *
                           Eigen::AngleAxisd(q_leg[0], model.body(BodyIndex(leg, 0)).axis_J);
  const Vector3 p_HipFoot = X_BHip.inverse() * CalcLegFootPosition(model, leg, q_leg);
  return p_HipFoot.z() < -1e-3;
}

TEST(LegKinematicsTest, InverseOfForwardKinematicsReturnsTheJointAnglesOnAllLegs) {
  const RobotModel& model = Aliengo();
  std::mt19937 rng(2024);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    int checked = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const Vector3 q = testing::RandomJoints(model, rng).segment<3>(3 * leg);
      if (!FootBelowThighJoint(model, leg, q)) continue;
      Vector3 q_ik;
      ASSERT_EQ(SolveLegInverseKinematics(model, leg, CalcLegFootPosition(model, leg, q), &q_ik),
                IkStatus::kOk) << "leg " << leg << " q " << q.transpose();
      EXPECT_LT((q_ik - q).norm(), 1e-9) << "leg " << leg << " q " << q.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 1000) << "too few samples in the IK's branch on leg " << leg;
  }
}

TEST(LegKinematicsTest, FootAboveTheThighAxisIsSolvedWithinTheLimits) {
  // FR thigh at 3.0 rad (pointing up and back), inside every limit: the foot lies above the
  // thigh axis, which the standing branch alone cannot reach.
  const RobotModel& model = Aliengo();
  const Vector3 q(0.0, 3.0, -1.0);
  ASSERT_TRUE(WithinLimits(model, 0, q));
  ASSERT_FALSE(FootBelowThighJoint(model, 0, q));
  const Vector3 target = CalcLegFootPosition(model, 0, q);
  Vector3 q_ik;
  ASSERT_EQ(SolveLegInverseKinematics(model, 0, target, &q_ik), IkStatus::kOk);
  EXPECT_LT((CalcLegFootPosition(model, 0, q_ik) - target).norm(), 1e-9);
  EXPECT_LT((q_ik - q).norm(), 1e-9) << q_ik.transpose();
}

// Random poses within the limits on every leg (seeded), both branches: the foot of the solution
// is the target, kOk; with the pose itself as the seed the solution is that pose, also where both
// branches are within the limits and the unseeded IK takes the standing one.
TEST(LegKinematicsTest, BothBranchesAgainstForwardKinematicsOnRandomPosesWithinTheLimits) {
  const RobotModel& model = Aliengo();
  std::mt19937 rng(16);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    int below = 0, above = 0, both = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const Vector3 q = testing::RandomJoints(model, rng).segment<3>(3 * leg);
      const Vector3 target = CalcLegFootPosition(model, leg, q);
      ++(FootBelowThighJoint(model, leg, q) ? below : above);
      Vector3 q_ik;
      ASSERT_EQ(SolveLegInverseKinematics(model, leg, target, &q_ik), IkStatus::kOk)
          << "leg " << leg << " q " << q.transpose();
      EXPECT_TRUE(WithinLimits(model, leg, q_ik)) << q_ik.transpose();
      EXPECT_LT((CalcLegFootPosition(model, leg, q_ik) - target).norm(), 1e-9)
          << "leg " << leg << " q " << q.transpose() << " q_ik " << q_ik.transpose();
      if ((q_ik - q).norm() > 1e-6) ++both;  // the other branch is within the limits too
      Vector3 q_seeded;
      ASSERT_EQ(SolveLegInverseKinematics(model, leg, target, q, &q_seeded), IkStatus::kOk);
      EXPECT_LT((q_seeded - q).norm(), 1e-9) << "leg " << leg << " q " << q.transpose();
    }
    EXPECT_GT(below, 500) << leg;
    EXPECT_GT(above, 500) << leg;
    EXPECT_GT(both, 10) << leg;  // where the seed decides
  }
}

TEST(LegKinematicsTest, TargetBeyondTheStretchedLegIsOutOfReach) {
  const RobotModel& model = Aliengo();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vector3 target = model.leg_geometry(leg).p_BHip + Vector3(0.0, model.leg_geometry(leg).hip_to_thigh_y, -0.6);
    Vector3 q;
    EXPECT_EQ(SolveLegInverseKinematics(model, leg, target, &q), IkStatus::kOutOfReach);
    EXPECT_TRUE(WithinLimits(model, leg, q)) << q.transpose();
  }
}

TEST(LegKinematicsTest, TargetInsideTheHipOffsetIsOutOfReach) {
  const RobotModel& model = Aliengo();
  Vector3 q;
  EXPECT_EQ(SolveLegInverseKinematics(model, 0, model.p_BHip(0) + Vector3(0.0, 0.0, -0.05), &q),
            IkStatus::kOutOfReach);
}

TEST(LegKinematicsTest, NearlyStretchedLegExceedsTheKneeLimit) {
  // Straight down at 0.49 m needs a knee angle of about -0.40 rad; its limit is -0.6458 rad.
  const RobotModel& model = Aliengo();
  const int leg = 1;
  const Vector3 target = model.p_BHip(leg) + Vector3(0.0, model.leg_geometry(leg).hip_to_thigh_y, -0.49);
  Vector3 q;
  EXPECT_EQ(SolveLegInverseKinematics(model, leg, target, &q), IkStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(q[2], model.joint_limits(JointIndex(leg, 2)).upper);
}

TEST(LegKinematicsTest, HipBeyondItsLimitIsClampedAndReported) {
  const RobotModel& model = Aliengo();
  const int leg = 2;
  const Vector3 target = CalcLegFootPosition(model, leg, Vector3(1.4, 0.67, -1.3));
  Vector3 q;
  EXPECT_EQ(SolveLegInverseKinematics(model, leg, target, &q), IkStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(q[0], model.joint_limits(JointIndex(leg, 0)).upper);
  EXPECT_NEAR(q[1], 0.67, 1e-9);
  EXPECT_NEAR(q[2], -1.3, 1e-9);
}

TEST(LegKinematicsTest, NominalStanceStandsTheTrunkAt0424m) {
  // docs/aliengo-parameters.md §7: feet 0.398 m below the trunk origin, + 0.0265 m foot radius.
  const RobotModel& model = Aliengo();
  const Vector12 q = NominalStanceJoints();
  EXPECT_NEAR(CalcStandingHeight(model, q), 0.424, 1e-3);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(CalcLegFootPosition(model, leg, q.segment<3>(3 * leg)).z(), -0.398, 1e-3) << leg;
  }
}

}  // namespace
}  // namespace surefoot::model
