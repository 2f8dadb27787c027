// The sensors: protocol quantisation, seeded noise, IMU bias and the accelerometer's specific
// force.

#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace surefoot::sim {
namespace {

RobotTruth StandingTruth() {
  RobotTruth truth;
  for (int j = 0; j < 12; ++j) {
    truth.q[j] = 0.1 * j - 0.5;
    truth.qd[j] = 0.3 * j - 2.0;
  }
  return truth;
}

hal::RobotState Sample(SensorModel* sensors, const RobotTruth& truth) {
  hal::RobotState state;
  const model::Vector12 torque = model::Vector12::Constant(5.0);
  const model::Vector12 temperature = model::Vector12::Constant(30.0);
  sensors->Sample(truth, torque, temperature, 9.81, std::chrono::milliseconds(4), &state);
  return state;
}

TEST(SensorsTest, QuantisesPositionToSixteenBitsOverTwentyFiveRadians) {
  const double step = 25.0 / 65535.0;
  const double q = Quantize(0.123456, 25.0, 16);
  EXPECT_NEAR(std::remainder(q + 12.5, step), 0.0, 1e-12);
  EXPECT_LE(std::abs(q - 0.123456), 0.5 * step + 1e-15);
  EXPECT_DOUBLE_EQ(Quantize(40.0, 25.0, 16), 12.5);  // clamped to the span
}

TEST(SensorsTest, SameSeedGivesTheSameReadings) {
  SensorModel a(SensorConfig{}, 42);
  SensorModel b(SensorConfig{}, 42);
  const RobotTruth truth = StandingTruth();
  for (int i = 0; i < 10; ++i) {
    const hal::RobotState sa = Sample(&a, truth);
    const hal::RobotState sb = Sample(&b, truth);
    for (int j = 0; j < 12; ++j) {
      EXPECT_EQ(sa.joints[j].position, sb.joints[j].position);
      EXPECT_EQ(sa.joints[j].torque, sb.joints[j].torque);
    }
    EXPECT_EQ(sa.imu.gyro_B, sb.imu.gyro_B);
    EXPECT_EQ(sa.imu.accel_B, sb.imu.accel_B);
  }
}

TEST(SensorsTest, DifferentSeedsGiveDifferentReadings) {
  SensorModel a(SensorConfig{}, 1);
  SensorModel b(SensorConfig{}, 2);
  const RobotTruth truth = StandingTruth();
  const hal::RobotState sa = Sample(&a, truth);
  const hal::RobotState sb = Sample(&b, truth);
  int differing = 0;  // torque noise spans several quanta, so readings rarely coincide
  for (int j = 0; j < 12; ++j) differing += sa.joints[j].torque != sb.joints[j].torque;
  EXPECT_GE(differing, 8);
  EXPECT_NE(a.gyro_bias(), b.gyro_bias());
}

TEST(SensorsTest, PositionNoiseHasTheConfiguredSpread) {
  SensorConfig config;
  config.position_noise_rad = 0.01;  // far above the quantum
  SensorModel sensors(config, 5);
  const RobotTruth truth = StandingTruth();
  double sum2 = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double error = Sample(&sensors, truth).joints[3].position - truth.q[3];
    sum2 += error * error;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
}

TEST(SensorsTest, AccelerometerAtRestReadsGravityUpPlusItsBias) {
  SensorConfig config;
  config.accel_noise_mps2 = 0.0;
  SensorModel sensors(config, 9);
  const hal::RobotState state = Sample(&sensors, StandingTruth());
  EXPECT_DOUBLE_EQ(state.imu.accel_B[2], 9.81 + sensors.accel_bias().z());
  EXPECT_DOUBLE_EQ(state.imu.accel_B[0], sensors.accel_bias().x());
}

TEST(SensorsTest, GyroAtRestReadsItsBias) {
  SensorConfig config;
  config.gyro_noise_radps = 0.0;
  SensorModel sensors(config, 9);
  const hal::RobotState state = Sample(&sensors, StandingTruth());
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(state.imu.gyro_B[i], sensors.gyro_bias()[i]);
}

TEST(SensorsTest, RefusesNegativeNoise) {
  SensorConfig config;
  config.torque_noise_nm = -0.1;
  try {
    SensorModel sensors(config, 1);
    FAIL() << "accepted negative noise";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "sim sensors: torque_noise_nm = -0.1 is out of range (allowed >= 0)");
  }
}

}  // namespace
}  // namespace surefoot::sim
