// Cross-checks of the rigid-body algorithms against each other and against finite differences of
// forward kinematics, at seeded random states (random base pose, joints within limits).

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "model/spatial.h"
#include "tests/model/model_test_util.h"

namespace surefoot::model {
namespace {

using testing::Aliengo;
using testing::Move;
using testing::RandomConfiguration;
using testing::RandomVector18;

constexpr int kTrials = 20;
constexpr double kStep = 1e-6;  // central differences: truncation ~1e-12, round-off ~1e-10

class DynamicsTest : public ::testing::Test {
 protected:
  const RobotModel& model_ = Aliengo();
  RobotData data_{model_};
  std::mt19937 rng_{12345};
};

TEST_F(DynamicsTest, InverseDynamicsEqualsMassMatrixTimesAccelerationPlusBias) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_, 2.0);
    const Vector18 vdot = RandomVector18(rng_, 5.0);
    const Vector18 tau = CalcInverseDynamics(model_, config, v, vdot, kGravity_W, &data_);
    const Vector18 h = CalcNonlinearEffects(model_, config, v, kGravity_W, &data_);
    CalcMassMatrix(model_, config, &data_);
    EXPECT_LT((tau - (data_.M * vdot + h)).norm(), 1e-10 * tau.norm()) << "trial " << trial;
  }
}

TEST_F(DynamicsTest, MassMatrixIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < kTrials; ++trial) {
    CalcMassMatrix(model_, RandomConfiguration(model_, rng_), &data_);
    EXPECT_EQ(data_.M, data_.M.transpose());
    EXPECT_EQ(Eigen::LLT<Matrix18>(data_.M).info(), Eigen::Success);
  }
}

// Power balance: v^T C(q, v) v = 1/2 v^T Mdot v (Mdot by finite differences along v). This checks
// the velocity terms of RNEA against CRBA independently of the acceleration terms.
TEST_F(DynamicsTest, CoriolisPowerEqualsHalfTheRateOfChangeOfInertia) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_, 2.0);
    const double coriolis_power = v.dot(CalcNonlinearEffects(model_, config, v, Vector3::Zero(), &data_));
    CalcMassMatrix(model_, Move(config, v, kStep), &data_);
    const Matrix18 M_plus = data_.M;
    CalcMassMatrix(model_, Move(config, v, -kStep), &data_);
    const Matrix18 M_dot = (M_plus - data_.M) / (2.0 * kStep);
    EXPECT_NEAR(coriolis_power, 0.5 * v.dot(M_dot * v), 1e-6 * (1.0 + std::abs(coriolis_power)))
        << "trial " << trial;
  }
}

TEST_F(DynamicsTest, KineticEnergySummedOverBodiesEqualsHalfVMV) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_, 2.0);
    const double energy = CalcKineticEnergy(model_, config, v, &data_);
    CalcMassMatrix(model_, config, &data_);
    EXPECT_NEAR(energy, 0.5 * v.dot(data_.M * v), 1e-12 * energy) << "trial " << trial;
    EXPECT_GT(energy, 0.0);
  }
}

TEST_F(DynamicsTest, FloatingBaseFootJacobiansMatchFiniteDifferencesOfForwardKinematics) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_);
    CalcForwardKinematics(model_, Move(config, v, kStep), &data_);
    const std::array<Vector3, kNumLegs> p_plus = data_.p_WF;
    CalcForwardKinematics(model_, Move(config, v, -kStep), &data_);
    const std::array<Vector3, kNumLegs> p_minus = data_.p_WF;
    CalcForwardKinematics(model_, config, &data_);
    CalcFootJacobians(model_, config, &data_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vector3 numeric = (p_plus[leg] - p_minus[leg]) / (2.0 * kStep);
      EXPECT_LT((data_.J_WF[leg] * v - numeric).norm(), 1e-8) << "trial " << trial << " leg " << leg;
    }
  }
}

TEST_F(DynamicsTest, LegJacobiansMatchFiniteDifferencesOfLegForwardKinematics) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    CalcForwardKinematics(model_, config, &data_);
    CalcFootJacobians(model_, config, &data_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vector3 q_leg = config.q.segment<3>(3 * leg);
      Matrix3 numeric;
      for (int j = 0; j < 3; ++j) {
        const Vector3 dq = kStep * Vector3::Unit(j);
        numeric.col(j) = (CalcLegFootPosition(model_, leg, q_leg + dq) -
                          CalcLegFootPosition(model_, leg, q_leg - dq)) / (2.0 * kStep);
      }
      EXPECT_LT((CalcLegJacobian(model_, leg, q_leg) - numeric).norm(), 1e-8) << "leg " << leg;
      EXPECT_LT((data_.J_BF_leg[leg] - numeric).norm(), 1e-8) << "leg " << leg;
    }
  }
}

TEST_F(DynamicsTest, LegForwardKinematicsAgreesWithWholeBodyForwardKinematics) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    CalcForwardKinematics(model_, config, &data_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vector3 p_BF = CalcLegFootPosition(model_, leg, config.q.segment<3>(3 * leg));
      EXPECT_LT((p_BF - data_.p_BF[leg]).norm(), 1e-14);
      EXPECT_LT((config.X_WB * p_BF - data_.p_WF[leg]).norm(), 1e-12);
    }
  }
}

// h_G = A_G v against the momentum of the bodies, each from finite differences of its pose:
// linear sum m_i cdot_i; angular about the CoM sum (c_i - c) x m_i cdot_i + R_i I_i R_i^T w_i.
TEST_F(DynamicsTest, CentroidalMomentumMatrixMatchesMomentumSummedOverBodies) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_);
    CalcForwardKinematics(model_, Move(config, v, kStep), &data_);
    const std::array<Isometry3, kNumBodies> X_plus = data_.X_WBody;
    CalcForwardKinematics(model_, Move(config, v, -kStep), &data_);
    const std::array<Isometry3, kNumBodies> X_minus = data_.X_WBody;
    CalcForwardKinematics(model_, config, &data_);
    const Vector3 p_WCm = CalcCenterOfMass(model_, &data_);

    Vector3 linear = Vector3::Zero();
    Vector3 angular = Vector3::Zero();
    for (int i = 0; i < kNumBodies; ++i) {
      const SpatialInertia& inertia = model_.body(i).inertia;
      const Vector3 c_plus = X_plus[i] * inertia.p_BCm;
      const Vector3 c_minus = X_minus[i] * inertia.p_BCm;
      const Vector3 c_dot = (c_plus - c_minus) / (2.0 * kStep);
      const Matrix3& R = data_.X_WBody[i].linear();
      const Matrix3 R_dot = (X_plus[i].linear() - X_minus[i].linear()) / (2.0 * kStep);
      const Matrix3 W = R_dot * R.transpose();  // [w]x in W
      const Vector3 w(W(2, 1), W(0, 2), W(1, 0));
      linear += inertia.mass * c_dot;
      angular += (data_.X_WBody[i] * inertia.p_BCm - p_WCm).cross(inertia.mass * c_dot) +
                 R * inertia.I_BCm * R.transpose() * w;
    }
    const Vector6 h_G = CalcCentroidalMomentumMatrix(model_, config, &data_) * v;
    EXPECT_LT((h_G.head<3>() - linear).norm(), 1e-7) << "trial " << trial;
    EXPECT_LT((h_G.tail<3>() - angular).norm(), 1e-7) << "trial " << trial;
    EXPECT_LT((data_.p_WCm - p_WCm).norm(), 1e-12) << "CMM's CoM differs from CalcCenterOfMass";
  }
}

// At rest (v = 0, vdot = 0) each leg joint holds the gravity moment of the bodies beyond it:
// tau_j = -axis_j . sum_k (c_k - p_j) x m_k g, with positions and axes in W.
TEST_F(DynamicsTest, StaticBiasTorquesHoldTheGravityMomentOfTheDistalBodies) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    CalcForwardKinematics(model_, config, &data_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Vector3 expected;
      for (int j = 0; j < 3; ++j) {
        const Isometry3& X_WJ = data_.X_WBody[BodyIndex(leg, j)];
        const Vector3 axis_W = X_WJ.linear() * model_.body(BodyIndex(leg, j)).axis_J;
        Vector3 moment = Vector3::Zero();
        for (int k = j; k < 3; ++k) {
          const SpatialInertia& inertia = model_.body(BodyIndex(leg, k)).inertia;
          const Vector3 p_WCk = data_.X_WBody[BodyIndex(leg, k)] * inertia.p_BCm;
          moment += (p_WCk - X_WJ.translation()).cross(inertia.mass * kGravity_W);
        }
        expected[j] = -axis_W.dot(moment);
      }
      const Vector3 h = CalcLegBiasTorques(model_, config, Vector18::Zero(), kGravity_W, leg, &data_);
      EXPECT_LT((h - expected).norm(), 1e-12) << "trial " << trial << " leg " << leg;
    }
  }
}

// The paper's contact force estimate f = -(J^T)^-1 (tau - h): with a foot force f_W at a moving
// robot, the leg's torques are tau = h - (J_WF^T f_W)_leg, and the estimate in B must return
// R_WB^T f_W. Ties CalcLegBiasTorques to CalcNonlinearEffects and J_BF_leg to J_WF.
TEST_F(DynamicsTest, LegBiasTorquesRecoverAFootForceThroughTheJacobianTranspose) {
  int checked = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Configuration config = RandomConfiguration(model_, rng_);
    const Vector18 v = RandomVector18(rng_);
    const Vector3 f_W = 100.0 * RandomVector18(rng_).head<3>();
    CalcForwardKinematics(model_, config, &data_);
    CalcFootJacobians(model_, config, &data_);
    const Vector18 h = CalcNonlinearEffects(model_, config, v, kGravity_W, &data_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Matrix3& J = data_.J_BF_leg[leg];
      if (std::abs(J.determinant()) < 1e-4) continue;  // near a singular pose the estimate is ill-posed
      const Vector3 tau = h.segment<3>(6 + 3 * leg) - (data_.J_WF[leg].transpose() * f_W).segment<3>(6 + 3 * leg);
      const Vector3 h_leg = CalcLegBiasTorques(model_, config, v, kGravity_W, leg, &data_);
      const Vector3 f_B = -J.transpose().inverse() * (tau - h_leg);
      EXPECT_LT((f_B - config.X_WB.linear().transpose() * f_W).norm(), 1e-8 * f_W.norm())
          << "trial " << trial << " leg " << leg;
      ++checked;
    }
  }
  EXPECT_GT(checked, kTrials * kNumLegs / 2);
}

TEST_F(DynamicsTest, StandingRobotNeedsItsWeightAsBaseForce) {
  // With v = vdot = 0 the base row of RNEA is the wrench holding the whole robot against gravity.
  Configuration config = RandomConfiguration(model_, rng_);
  const Vector18 tau = CalcNonlinearEffects(model_, config, Vector18::Zero(), kGravity_W, &data_);
  const Vector3 force_W = config.X_WB.linear() * tau.head<3>();
  EXPECT_LT((force_W - Vector3(0.0, 0.0, 24.937 * 9.81)).norm(), 1e-9);
}

}  // namespace
}  // namespace surefoot::model
