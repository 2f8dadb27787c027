// The gyro bias learned from the IMU's attitude (estimation/gyro_bias.h): a body rocking in roll,
// pitch and yaw as the probing walk's base does, a constant bias, white noise on the attitude and
// the rate as the simulator draws them (config/sim.yaml's imu figures), all seeded.

#include "estimation/gyro_bias.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace surefoot::estimation {
namespace {

using model::Matrix3;
using model::Vector3;

Matrix3 Exp(const Vector3& v) {
  const double angle = v.norm();
  return angle > 0.0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix() : Matrix3::Identity();
}

// Runs `seconds` at 250 Hz and returns the estimator.
GyroBiasEstimator Rock(const config::GyroBiasConfig& settings, const Vector3& bias, double seconds,
                      unsigned seed, double amplitude = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> attitude_noise(0.0, 1e-3);  // rad, per axis
  std::normal_distribution<double> rate_noise(0.0, 3e-3);      // rad/s, per axis
  auto noise = [&rng](std::normal_distribution<double>& n) {
    return Vector3(n(rng), n(rng), n(rng));
  };
  constexpr double kDt = 0.004;
  GyroBiasEstimator estimator(settings);
  Matrix3 R = Eigen::AngleAxisd(0.4, Vector3::UnitZ()).toRotationMatrix();
  estimator.Restart(R * Exp(noise(attitude_noise)));
  const double two_pi = 2.0 * std::numbers::pi;
  for (double t = 0.0; t < seconds; t += kDt) {
    const Vector3 w = amplitude * Vector3(0.3 * std::sin(two_pi * 0.5 * t),
                                          0.2 * std::cos(two_pi * 0.3 * t),
                                          0.1 * std::sin(two_pi * 0.1 * t));
    R = R * Exp(w * kDt);
    estimator.Update(kDt, R * Exp(noise(attitude_noise)), w + bias + noise(rate_noise));
  }
  return estimator;
}

TEST(GyroBiasTest, LearnsAConstantBiasWhileTheBodyRocks) {
  const Vector3 bias(5e-3, -4e-3, 3e-3);
  const GyroBiasEstimator estimator = Rock(config::GyroBiasConfig{}, bias, 60.0, 7);
  EXPECT_GE(estimator.windows(), 29);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(estimator.bias()[i], bias[i], 5e-4) << "axis " << i;
}

TEST(GyroBiasTest, ARateWithoutBiasLearnsNone) {
  const GyroBiasEstimator estimator = Rock(config::GyroBiasConfig{}, Vector3::Zero(), 60.0, 8);
  EXPECT_LT(estimator.bias().lpNorm<Eigen::Infinity>(), 5e-4);
}

TEST(GyroBiasTest, GainZeroLearnsNothingAndReturnsTheRateAsMeasured) {
  config::GyroBiasConfig off;
  off.gain = 0.0;
  const GyroBiasEstimator estimator = Rock(off, Vector3(5e-3, 0.0, 0.0), 20.0, 9);
  EXPECT_EQ(estimator.bias(), Vector3::Zero());
}

TEST(GyroBiasTest, TheCorrectedRateIsTheMeasuredOneLessTheBias) {
  const Vector3 bias(5e-3, -4e-3, 3e-3);
  GyroBiasEstimator estimator = Rock(config::GyroBiasConfig{}, bias, 30.0, 10);
  const Vector3 learned = estimator.bias();
  const Vector3 w(0.1, -0.2, 0.3);
  const Vector3 corrected = estimator.Update(0.004, Matrix3::Identity(), w);
  EXPECT_TRUE(corrected.isApprox(w - learned, 1e-12));
}

TEST(GyroBiasTest, RestartKeepsTheLearnedBias) {
  const Vector3 bias(5e-3, -4e-3, 3e-3);
  GyroBiasEstimator estimator = Rock(config::GyroBiasConfig{}, bias, 30.0, 11);
  const Vector3 learned = estimator.bias();
  estimator.Restart(Matrix3::Identity());
  EXPECT_EQ(estimator.bias(), learned);
}

TEST(GyroBiasTest, ANonFiniteOrZeroStepRestartsTheWindowWithoutLearning) {
  GyroBiasEstimator estimator;
  estimator.Restart(Matrix3::Identity());
  estimator.Update(std::nan(""), Matrix3::Identity(), Vector3(1.0, 0.0, 0.0));
  estimator.Update(0.0, Matrix3::Identity(), Vector3(1.0, 0.0, 0.0));
  EXPECT_EQ(estimator.bias(), Vector3::Zero());
  EXPECT_EQ(estimator.windows(), 0);
}

TEST(GyroBiasTest, RefusesAWindowOrGainOutOfRangeNamingTheField) {
  config::GyroBiasConfig bad;
  bad.window_s = 0.0;
  try {
    Validate(bad);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "estimation.gyro_bias.window_s = 0 is out of range: (0, 60] s");
  }
  bad = config::GyroBiasConfig{};
  bad.gain = 1.5;
  try {
    Validate(bad);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "estimation.gyro_bias.gain = 1.5 is out of range: [0, 1]");
  }
  bad.gain = std::nan("");
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace surefoot::estimation
