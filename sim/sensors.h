#pragma once
/// @file
/// The robot's sensors as the controller sees them: joint encoders (noise, then the motor
/// protocol's fixed-point quantisation of position, velocity and torque), motor temperatures, and
/// an IMU (orientation, gyro with a constant per-run bias, accelerometer with bias) with white
/// noise. Every random number comes from one std::mt19937_64 seeded by the run's seed.

#include <array>
#include <chrono>
#include <cstdint>
#include <random>

#include "hal/hardware.h"
#include "model/robot_model.h"
#include "sim/ground_truth.h"

namespace surefoot::sim {

/// Noise and resolution figures: a value. Standard deviations are per sample (per axis for the
/// IMU). Validate() says what is out of range.
struct SensorConfig {
  // Joint side, as the MIT protocol reports it: an unsigned field of `bits` bits spanning `range`
  // symmetric about zero (16-bit position over 25 rad: 3.8e-4 rad a count).
  double position_range_rad = 25.0;     ///< > 0
  int position_bits = 16;               ///< 2 .. 32
  double position_noise_rad = 2e-4;     ///< >= 0
  double velocity_range_radps = 130.0;  ///< > 0 (±65 rad/s)
  int velocity_bits = 12;               ///< 2 .. 32
  double velocity_noise_radps = 0.02;   ///< >= 0
  double torque_range_nm = 90.0;        ///< > 0 (±45 N m covers the calf's 44.4)
  int torque_bits = 12;                 ///< 2 .. 32
  double torque_noise_nm = 0.1;         ///< >= 0, on the motor (current-based) torque
  // Motor temperature: first order towards ambient + rise * tau^2.
  double ambient_temperature_c = 25.0;
  double temperature_rise_c_per_nm2 = 0.02;    ///< >= 0, steady-state rise per (N m)^2
  double temperature_time_constant_s = 120.0;  ///< > 0
  // IMU at the trunk origin, axes aligned with B.
  double orientation_noise_rad = 1e-3;  ///< >= 0, small random rotation of the reported attitude
  double gyro_noise_radps = 3e-3;       ///< >= 0
  double gyro_bias_radps = 5e-3;        ///< >= 0, std of the constant bias drawn per run and axis
  double accel_noise_mps2 = 0.05;       ///< >= 0
  double accel_bias_mps2 = 0.05;        ///< >= 0, std of the constant bias drawn per run and axis
};

/// Throws std::invalid_argument naming the field, its value and the allowed range.
void Validate(const SensorConfig& config);

/// `value` as a `bits`-bit unsigned field spanning [-range/2, range/2] encodes and decodes it:
/// clamped to the span, rounded to the nearest of 2^bits - 1 steps.
double Quantize(double value, double range, int bits);

/// The sensor set: a value (copying it copies the random generator's state).
class SensorModel {
 public:
  /// Validates `config` (throws std::invalid_argument) and draws the per-run IMU biases.
  SensorModel(const SensorConfig& config, std::uint64_t seed);

  /// Fills `state` from the true robot state, the motor torques (N m) and temperatures (deg C),
  /// stamped `stamp`. Real-time safe: allocates nothing.
  void Sample(const RobotTruth& truth, const model::Vector12& motor_torque,
              const model::Vector12& temperature_c, double gravity_mps2,
              std::chrono::nanoseconds stamp, hal::RobotState* state);

  const SensorConfig& config() const { return config_; }
  const model::Vector3& gyro_bias() const { return gyro_bias_; }
  const model::Vector3& accel_bias() const { return accel_bias_; }

 private:
  double Noise(double sigma);

  SensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  model::Vector3 gyro_bias_ = model::Vector3::Zero();
  model::Vector3 accel_bias_ = model::Vector3::Zero();
};

}  // namespace surefoot::sim
