#include "estimation/contact_estimator.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "estimation/contact_jacobians.h"
#include "tests/testing/aliengo.h"

namespace surefoot::estimation {
namespace {

using model::Matrix3;
using model::Vector12;
using model::Vector18;
using model::Vector3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

config::EstimationConfig MakeConfig(double threshold_n, int samples) {
  config::EstimationConfig c;
  c.contact_force_threshold_n = threshold_n;
  c.contact_samples = samples;
  return c;
}

std::array<double, 4> Forces(double fr, double fl, double rr, double rl) {
  return {fr, fl, rr, rl};
}

// ---- ContactDetector ----

TEST(ContactDetectorTest, TouchDownOnTheNthSuccessiveSampleOverTheThreshold) {
  ContactDetector detector(MakeConfig(30.0, 3));
  EXPECT_EQ(detector.Update(Forces(31.0, 0, 0, 0))[0], ContactEvent::kNone);
  EXPECT_EQ(detector.Update(Forces(80.0, 0, 0, 0))[0], ContactEvent::kNone);
  EXPECT_FALSE(detector.in_contact(0));
  EXPECT_EQ(detector.Update(Forces(45.0, 0, 0, 0))[0], ContactEvent::kTouchDown);
  EXPECT_TRUE(detector.in_contact(0));
  EXPECT_EQ(detector.Update(Forces(45.0, 0, 0, 0))[0], ContactEvent::kNone);
}

TEST(ContactDetectorTest, ASampleAtOrBelowTheThresholdRestartsTheCount) {
  ContactDetector detector(MakeConfig(30.0, 3));
  detector.Update(Forces(50.0, 0, 0, 0));
  detector.Update(Forces(50.0, 0, 0, 0));
  detector.Update(Forces(30.0, 0, 0, 0));  // equal is not over
  EXPECT_EQ(detector.pending_samples(0), 0);
  detector.Update(Forces(50.0, 0, 0, 0));
  EXPECT_EQ(detector.Update(Forces(50.0, 0, 0, 0))[0], ContactEvent::kNone);
  EXPECT_EQ(detector.Update(Forces(50.0, 0, 0, 0))[0], ContactEvent::kTouchDown);
}

TEST(ContactDetectorTest, LiftOffAfterAsManySuccessiveSamplesBelow) {
  ContactDetector detector(MakeConfig(30.0, 3));
  for (int k = 0; k < 3; ++k) detector.Update(Forces(0, 60.0, 0, 0));
  ASSERT_TRUE(detector.in_contact(1));
  EXPECT_EQ(detector.Update(Forces(0, 10.0, 0, 0))[1], ContactEvent::kNone);
  EXPECT_EQ(detector.Update(Forces(0, 40.0, 0, 0))[1], ContactEvent::kNone);  // a bounce
  EXPECT_EQ(detector.Update(Forces(0, 10.0, 0, 0))[1], ContactEvent::kNone);
  EXPECT_EQ(detector.Update(Forces(0, 10.0, 0, 0))[1], ContactEvent::kNone);
  EXPECT_TRUE(detector.in_contact(1));
  EXPECT_EQ(detector.Update(Forces(0, 10.0, 0, 0))[1], ContactEvent::kLiftOff);
  EXPECT_FALSE(detector.in_contact(1));
}

TEST(ContactDetectorTest, AMissingEstimateIsNoEvidenceOfContact) {
  ContactDetector detector(MakeConfig(30.0, 2));
  detector.Update(Forces(0, 0, 60.0, 0));
  detector.Update(Forces(0, 0, 60.0, 0));
  ASSERT_TRUE(detector.in_contact(2));
  detector.Update(Forces(0, 0, kNaN, 0));
  EXPECT_EQ(detector.Update(Forces(0, 0, kNaN, 0))[2], ContactEvent::kLiftOff);
  detector.Update(Forces(0, 0, kNaN, 0));
  EXPECT_FALSE(detector.in_contact(2));
}

TEST(ContactDetectorTest, LegsAreDetectedIndependently) {
  ContactDetector detector(MakeConfig(30.0, 3));
  detector.Update(Forces(50, 0, 50, 0));
  detector.Update(Forces(50, 50, 50, 0));
  const auto events = detector.Update(Forces(50, 50, 0, 50));
  EXPECT_EQ(events[0], ContactEvent::kTouchDown);
  EXPECT_EQ(events[1], ContactEvent::kNone);
  EXPECT_EQ(events[2], ContactEvent::kNone);
  EXPECT_EQ(events[3], ContactEvent::kNone);
  EXPECT_TRUE(detector.in_contact(0));
  EXPECT_FALSE(detector.in_contact(1));
  EXPECT_FALSE(detector.in_contact(2));
  EXPECT_EQ(detector.pending_samples(1), 2);
}

TEST(ContactDetectorTest, ThresholdAndSampleCountComeFromTheConfig) {
  ContactDetector detector(MakeConfig(60.0, 5));
  for (int k = 0; k < 10; ++k) detector.Update(Forces(55.0, 0, 0, 0));
  EXPECT_FALSE(detector.in_contact(0));
  for (int k = 0; k < 4; ++k) detector.Update(Forces(65.0, 0, 0, 0));
  EXPECT_FALSE(detector.in_contact(0));
  EXPECT_EQ(detector.Update(Forces(65.0, 0, 0, 0))[0], ContactEvent::kTouchDown);
}

TEST(ContactDetectorTest, DefaultsAreThePapersThreeSamples) {
  const ContactDetector detector{config::EstimationConfig{}};
  EXPECT_EQ(detector.samples(), 3);
  EXPECT_EQ(detector.threshold_n(), config::EstimationConfig{}.contact_force_threshold_n);
}

TEST(ContactDetectorTest, ClassifiesAgainstThePlan) {
  ContactDetector detector(MakeConfig(30.0, 1));
  detector.Update(Forces(50.0, 0, 50.0, 0));
  EXPECT_EQ(detector.Classify(0, false), ContactReport::kEarlyContact);
  EXPECT_EQ(detector.Classify(2, true), ContactReport::kContact);
  EXPECT_EQ(detector.Classify(1, true), ContactReport::kMissingContact);
  EXPECT_EQ(detector.Classify(3, false), ContactReport::kSwing);
  EXPECT_EQ(ToString(ContactReport::kEarlyContact), "early contact");
  EXPECT_EQ(ToString(ContactReport::kMissingContact), "missing contact");
}

TEST(ContactDetectorTest, ResetClearsEveryLeg) {
  ContactDetector detector(MakeConfig(30.0, 1));
  detector.Update(Forces(50, 50, 50, 50));
  detector.Reset();
  for (int leg = 0; leg < 4; ++leg) EXPECT_FALSE(detector.in_contact(leg));
}

TEST(ContactDetectorTest, RejectsABadThresholdWithTheValue) {
  try {
    ContactDetector detector(MakeConfig(-5.0, 3));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "estimation.contact_force_threshold_n is -5 N, must be finite and > 0");
  }
  EXPECT_THROW(ContactDetector(MakeConfig(kNaN, 3)), std::invalid_argument);
}

TEST(ContactDetectorTest, RejectsABadSampleCountWithTheValue) {
  try {
    ContactDetector detector(MakeConfig(30.0, 0));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "estimation.contact_samples is 0, must be >= 1");
  }
}

// ---- CalcLegContactForce ----

TEST(CalcLegContactForceTest, InvertsTheStaticTorqueOfAForce) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // Well conditioned by construction: entries of the perturbation within +-0.05, so the
    // singular values lie within 0.3 +- 0.15.
    const Matrix3 E =
        Matrix3::NullaryExpr([&]() { return normal(rng); }).cwiseMin(1.0).cwiseMax(-1.0);
    const Matrix3 J = 0.3 * Matrix3::Identity() + 0.05 * E;
    const Vector3 f = 100.0 * Vector3::NullaryExpr([&]() { return normal(rng); });
    const Vector3 h = 5.0 * Vector3::NullaryExpr([&]() { return normal(rng); });
    const Vector3 tau = h - J.transpose() * f;  // the leg's rows of the equations of motion at rest
    Vector3 f_est;
    ASSERT_TRUE(CalcLegContactForce(J, tau, h, &f_est));
    EXPECT_LE((f_est - f).norm(), 1e-9 * f.norm());
  }
}

TEST(CalcLegContactForceTest, ANearSingularJacobianGivesNoEstimate) {
  Matrix3 J;
  J << 0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 0.0, -0.4, -0.2;  // rank 2
  Vector3 f;
  EXPECT_FALSE(CalcLegContactForce(J, Vector3::Ones(), Vector3::Zero(), &f));
  EXPECT_TRUE(f.array().isNaN().all());
}

TEST(CalcLegContactForceTest, ANonFiniteTorqueGivesNoEstimate) {
  Vector3 f;
  EXPECT_FALSE(CalcLegContactForce(0.3 * Matrix3::Identity(), Vector3(1.0, kNaN, 0.0),
                                   Vector3::Zero(), &f));
  EXPECT_TRUE(f.array().isNaN().all());
}

// ---- CalcContactForces on the Aliengo model (the Estimator's path: contact-point Jacobians) ----

class ContactForcesTest : public ::testing::Test {
 protected:
  ContactForcesTest() : model_(surefoot::testing::Aliengo()), data_(model_) {}

  // Joint torques that hold the ground forces f_W (per leg, in W, at the contact points a foot
  // radius below the foot centres along n_W) in equilibrium with the bias torques:
  // tau = h - J_c^T f over the joint columns. J_c by central differences of forward kinematics
  // (the calf's material point at the contact), an independent path from CalcContactJacobians.
  Vector12 TorquesFor(const model::Configuration& config, const Vector18& v,
                      const std::array<Vector3, 4>& f_W, const Vector3& n_W = Vector3::UnitZ()) {
    model::RobotData data(model_);
    const Vector18 h = model::CalcNonlinearEffects(model_, config, v, model::kGravity_W, &data);
    Vector12 tau = h.tail<12>();
    for (int leg = 0; leg < 4; ++leg) {
      const int calf = model::BodyIndex(leg, 2);
      model::CalcForwardKinematics(model_, config, &data);
      const Vector3 p_WC =
          data.p_WF[static_cast<std::size_t>(leg)] - model_.foot_radius() * n_W;
      const Vector3 p_CalfC = data.X_WBody[static_cast<std::size_t>(calf)].inverse() * p_WC;
      constexpr double kStep = 1e-6;
      for (int j = 0; j < 3; ++j) {
        const int joint = model::JointIndex(leg, j);
        Vector3 p[2];
        for (int side = 0; side < 2; ++side) {
          model::Configuration moved = config;
          moved.q[joint] += side == 0 ? kStep : -kStep;
          model::CalcForwardKinematics(model_, moved, &data);
          p[side] = data.X_WBody[static_cast<std::size_t>(calf)] * p_CalfC;
        }
        tau[joint] -= ((p[0] - p[1]) / (2.0 * kStep)).dot(f_W[static_cast<std::size_t>(leg)]);
      }
    }
    return tau;
  }

  // What the Estimator does each cycle: kinematics, h, contact-point Jacobians, the forces.
  LegContactForces Estimate(const model::Configuration& config, const Vector18& v,
                            const Vector12& tau, const Vector3& n_W = Vector3::UnitZ()) {
    model::CalcForwardKinematics(model_, config, &data_);
    model::CalcFootJacobians(model_, config, &data_);
    const Vector18 h = model::CalcNonlinearEffects(model_, config, v, model::kGravity_W, &data_);
    std::array<model::Matrix3x18, model::kNumLegs> J_WC;
    CalcContactJacobians(model_, data_, n_W, &J_WC);
    LegContactForces forces;
    CalcContactForces(J_WC, config.X_WB.linear(), tau, h, n_W, &forces);
    return forces;
  }

  const model::RobotModel& model_;
  model::RobotData data_;
};

model::Configuration TiltedStance(double roll, double pitch) {
  model::Configuration config;
  config.q = model::NominalStanceJoints();
  config.X_WB.linear() = (Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
                          Eigen::AngleAxisd(roll, Vector3::UnitX())).toRotationMatrix();
  config.X_WB.translation() = Vector3(0.3, -0.2, 0.4);
  return config;
}

TEST_F(ContactForcesTest, RecoversTheForcesBehindTheTorquesInRandomStates) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE(trial);
    model::Configuration config = TiltedStance(0.2 * normal(rng), 0.2 * normal(rng));
    config.q += 0.2 * Vector12::NullaryExpr([&]() { return normal(rng); });
    const Vector18 v = 0.5 * Vector18::NullaryExpr([&]() { return normal(rng); });
    std::array<Vector3, 4> f_W;
    for (auto& f : f_W) {
      f = Vector3(20.0 * normal(rng), 20.0 * normal(rng), 60.0 + 20.0 * normal(rng));
    }
    const LegContactForces forces = Estimate(config, v, TorquesFor(config, v, f_W));
    for (int leg = 0; leg < 4; ++leg) {
      ASSERT_TRUE(forces[leg].valid) << leg;
      EXPECT_LE((forces[leg].f_W - f_W[leg]).norm(), 1e-8 * f_W[leg].norm()) << leg;
      EXPECT_LE((config.X_WB.linear() * forces[leg].f_B - f_W[leg]).norm(),
                1e-8 * f_W[leg].norm());
      EXPECT_NEAR(forces[leg].normal_force, f_W[leg].z(), 1e-8 * f_W[leg].norm());
    }
  }
}

TEST_F(ContactForcesTest, TheFootCentreJacobianWouldMissTheFrictionMoment) {
  // Why the contact point: the same torques read with the foot centre's Jacobian
  // (model::CalcLegJacobian) give a force that is off by more than the tolerance above.
  const model::Configuration config = TiltedStance(0.0, 0.0);
  const Vector18 v = Vector18::Zero();
  const std::array<Vector3, 4> f_W{Vector3(15, 0, 50), Vector3(0, 15, 50), Vector3(-10, 5, 40),
                                   Vector3(5, -5, 30)};
  const Vector12 tau = TorquesFor(config, v, f_W);
  const Vector18 h = model::CalcNonlinearEffects(model_, config, v, model::kGravity_W, &data_);
  for (int leg = 0; leg < 4; ++leg) {
    Vector3 f_B;
    const Matrix3 J_BF = model::CalcLegJacobian(model_, leg, config.q.segment<3>(3 * leg));
    ASSERT_TRUE(
        CalcLegContactForce(J_BF, tau.segment<3>(3 * leg), h.segment<3>(6 + 3 * leg), &f_B));
    EXPECT_GT((f_B - f_W[leg]).norm(), 0.1) << leg;  // level base: f_B = f_W
  }
}

TEST_F(ContactForcesTest, StandingStillTheNormalForcesCarryTheWeight) {
  // Forces that balance the floating base (its six rows of h), and the joint torques that go with
  // them: the estimated vertical forces must add up to m g, which only the base rows know about.
  const model::Configuration config = TiltedStance(0.05, -0.08);
  const Vector18 v = Vector18::Zero();
  model::CalcForwardKinematics(model_, config, &data_);
  model::CalcFootJacobians(model_, config, &data_);
  std::array<model::Matrix3x18, model::kNumLegs> J_WC;
  CalcContactJacobians(model_, data_, Vector3::UnitZ(), &J_WC);
  const Vector18 h = model::CalcNonlinearEffects(model_, config, v, model::kGravity_W, &data_);
  Eigen::Matrix<double, 6, 12> A;
  for (int leg = 0; leg < 4; ++leg) A.block<6, 3>(0, 3 * leg) = J_WC[leg].leftCols<6>().transpose();
  const Eigen::VectorXd f = A.completeOrthogonalDecomposition().solve(h.head<6>());
  std::array<Vector3, 4> f_W;
  for (int leg = 0; leg < 4; ++leg) f_W[leg] = f.segment<3>(3 * leg);
  const LegContactForces forces = Estimate(config, v, TorquesFor(config, v, f_W));
  double total_normal = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    ASSERT_TRUE(forces[leg].valid);
    EXPECT_GT(forces[leg].normal_force, 0.1 * model_.total_mass() * 9.81) << leg;
    total_normal += forces[leg].normal_force;
  }
  EXPECT_NEAR(total_normal, model_.total_mass() * 9.81, 1e-6 * model_.total_mass() * 9.81);
}

TEST_F(ContactForcesTest, NormalForceIsAlongTheGivenSurfaceNormal) {
  const model::Configuration config = TiltedStance(0.0, 0.0);
  const Vector18 v = Vector18::Zero();
  const std::array<Vector3, 4> f_W{Vector3(10, 0, 50), Vector3(0, 10, 50), Vector3(-5, 5, 40),
                                   Vector3(0, 0, 30)};
  const Vector3 n_W = Vector3(0.3, 0.0, 1.0).normalized();
  const LegContactForces forces = Estimate(config, v, TorquesFor(config, v, f_W, n_W), n_W);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_NEAR(forces[leg].normal_force, n_W.dot(f_W[leg]), 1e-8) << leg;
  }
}

TEST_F(ContactForcesTest, AStretchedLegOrAMissingTorqueGivesNoEstimate) {
  model::Configuration config = TiltedStance(0.0, 0.0);
  config.q.segment<3>(3) = Vector3::Zero();  // FL straight down: thigh and calf axes align
  const Vector18 v = Vector18::Zero();
  const std::array<Vector3, 4> f_W{Vector3(0, 0, 50), Vector3(0, 0, 50), Vector3(0, 0, 50),
                                   Vector3(0, 0, 50)};
  Vector12 tau = TorquesFor(config, v, f_W);
  tau[7] = kNaN;  // RR thigh not reporting
  const LegContactForces forces = Estimate(config, v, tau);
  EXPECT_TRUE(forces[0].valid);
  EXPECT_FALSE(forces[1].valid);
  EXPECT_FALSE(forces[2].valid);
  EXPECT_TRUE(forces[3].valid);
  EXPECT_TRUE(std::isnan(forces[1].normal_force));
  EXPECT_TRUE(std::isnan(forces[2].normal_force));
  EXPECT_TRUE(forces[2].f_W.array().isNaN().all());
}

TEST_F(ContactForcesTest, DetectsTouchDownWithinTheConfiguredSamples) {
  // A foot that lands: zero force, then the stance force. Contact is declared on the third sample.
  const model::Configuration config = TiltedStance(0.0, 0.0);
  const Vector18 v = Vector18::Zero();
  ContactDetector detector{config::EstimationConfig{}};
  int touch_down_sample = -1;
  for (int sample = 0; sample < 10; ++sample) {
    const double fz = sample < 4 ? 0.0 : 60.0;  // lands at sample 4
    const std::array<Vector3, 4> f_W{Vector3(0, 0, fz), Vector3(0, 0, 60), Vector3(0, 0, 60),
                                     Vector3(0, 0, 60)};
    const LegContactForces forces = Estimate(config, v, TorquesFor(config, v, f_W));
    std::array<double, 4> normal{};
    for (int leg = 0; leg < 4; ++leg) normal[leg] = forces[leg].normal_force;
    if (detector.Update(normal)[0] == ContactEvent::kTouchDown) touch_down_sample = sample;
  }
  EXPECT_EQ(touch_down_sample, 4 + 2);
}

}  // namespace
}  // namespace surefoot::estimation
