// The motor model: the driver's PD law per mode, the torque limit, the velocity-torque curve.

#include "sim/motor_model.h"

#include <gtest/gtest.h>

namespace surefoot::sim {
namespace {

MotorParams Motor() {
  MotorParams p;
  p.torque_limit_nm = 30.0;
  p.full_torque_speed_radps = 10.0;
  p.no_load_speed_radps = 30.0;
  p.viscous_damping_nm_s = 0.2;
  p.damping_kd_nm_s = 1.5;
  return p;
}

hal::JointCommand Pd(double q, double qd, double kp, double kd, double tau) {
  return hal::JointCommand{hal::CommandMode::kPd, q, qd, kp, kd, tau};
}

TEST(MotorModelTest, PdModeExecutesTheProtocolsLaw) {
  EXPECT_DOUBLE_EQ(CalcDriverTorque(Motor(), Pd(1.0, 0.5, 20.0, 2.0, 3.0), 0.9, 0.1),
                   20.0 * 0.1 + 2.0 * 0.4 + 3.0);
}

TEST(MotorModelTest, DampingModeUsesTheDefaultGainWhenTheCommandHasNone) {
  hal::JointCommand damping{hal::CommandMode::kDamping, 0.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(CalcDriverTorque(Motor(), damping, 0.3, 2.0), -1.5 * 2.0);
  damping.kd = 4.0;
  EXPECT_DOUBLE_EQ(CalcDriverTorque(Motor(), damping, 0.3, 2.0), -4.0 * 2.0);
}

TEST(MotorModelTest, OffModeGivesNoTorque) {
  hal::JointCommand off = Pd(1.0, 0.0, 50.0, 1.0, 5.0);
  off.mode = hal::CommandMode::kOff;
  EXPECT_EQ(CalcDriverTorque(Motor(), off, 0.0, 1.0), 0.0);
}

TEST(MotorModelTest, TorqueIsClampedToTheLimitAtRest) {
  EXPECT_DOUBLE_EQ(CalcMotorTorque(Motor(), Pd(0.0, 0.0, 0.0, 0.0, 80.0), 0.0, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(CalcMotorTorque(Motor(), Pd(0.0, 0.0, 0.0, 0.0, -80.0), 0.0, 0.0), -30.0);
  EXPECT_DOUBLE_EQ(CalcMotorTorque(Motor(), Pd(0.0, 0.0, 0.0, 0.0, 12.0), 0.0, 0.0), 12.0);
}

TEST(MotorModelTest, DrivingTorqueFallsLinearlyToZeroAtTheNoLoadSpeed) {
  const MotorParams p = Motor();
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(p, 1.0, 10.0), 30.0);    // knee of the curve
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(p, 1.0, 20.0), 15.0);    // half way down
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(p, -1.0, -20.0), 15.0);  // same backwards
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(p, 1.0, 30.0), 0.0);
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(p, 1.0, 45.0), 0.0);
  EXPECT_DOUBLE_EQ(ClampMotorTorque(p, 25.0, 25.0), 7.5);
}

TEST(MotorModelTest, BrakingGetsTheFullTorqueAtAnySpeed) {
  EXPECT_DOUBLE_EQ(CalcTorqueLimit(Motor(), -1.0, 25.0), 30.0);
  EXPECT_DOUBLE_EQ(ClampMotorTorque(Motor(), -40.0, 25.0), -30.0);
}

TEST(MotorModelTest, JointTorqueLosesTheViscousDamping) {
  EXPECT_DOUBLE_EQ(CalcJointTorque(Motor(), 10.0, 5.0), 10.0 - 0.2 * 5.0);
}

TEST(MotorModelTest, RefusesACurveThatEndsBeforeItsKnee) {
  MotorParams p = Motor();
  p.full_torque_speed_radps = 40.0;
  try {
    Validate(p, "FR_calf_joint");
    FAIL() << "accepted a knee above the no-load speed";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "motor FR_calf_joint: full_torque_speed_radps = 40 is out of range (allowed 0 .. "
                 "no_load_speed_radps)");
  }
}

}  // namespace
}  // namespace surefoot::sim
