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
  // PARAMETERS.md section 7: feet 0.398 m below the trunk origin, + 0.0265 m foot radius.
  const RobotModel& model = Aliengo();
  const Vector12 q = NominalStanceJoints();
  EXPECT_NEAR(CalcStandingHeight(model, q), 0.424, 1e-3);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(CalcLegFootPosition(model, leg, q.segment<3>(3 * leg)).z(), -0.398, 1e-3) << leg;
  }
}

}  // namespace
}  // namespace surefoot::model
