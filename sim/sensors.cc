#include "sim/sensors.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::sim {
namespace {

template <typename T>
void Require(bool ok, const char* field, T value, const char* range) {
  if (ok) return;
  std::ostringstream message;
  message << "sim sensors: " << field << " = " << value << " is out of range (allowed " << range
          << ")";
  throw std::invalid_argument(message.str());
}

bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void Validate(const SensorConfig& c) {
  Require(Positive(c.position_range_rad), "position_range_rad", c.position_range_rad, "> 0");
  Require(c.position_bits >= 2 && c.position_bits <= 32, "position_bits", c.position_bits,
          "2 .. 32");
  Require(NonNegative(c.position_noise_rad), "position_noise_rad", c.position_noise_rad, ">= 0");
  Require(Positive(c.velocity_range_radps), "velocity_range_radps", c.velocity_range_radps, "> 0");
  Require(c.velocity_bits >= 2 && c.velocity_bits <= 32, "velocity_bits", c.velocity_bits,
          "2 .. 32");
  Require(NonNegative(c.velocity_noise_radps), "velocity_noise_radps", c.velocity_noise_radps,
          ">= 0");
  Require(Positive(c.torque_range_nm), "torque_range_nm", c.torque_range_nm, "> 0");
  Require(c.torque_bits >= 2 && c.torque_bits <= 32, "torque_bits", c.torque_bits, "2 .. 32");
  Require(NonNegative(c.torque_noise_nm), "torque_noise_nm", c.torque_noise_nm, ">= 0");
  Require(std::isfinite(c.ambient_temperature_c) && c.ambient_temperature_c > -50.0 &&
              c.ambient_temperature_c < 100.0,
          "ambient_temperature_c", c.ambient_temperature_c, "-50 .. 100");
  Require(NonNegative(c.temperature_rise_c_per_nm2), "temperature_rise_c_per_nm2",
          c.temperature_rise_c_per_nm2, ">= 0");
  Require(Positive(c.temperature_time_constant_s), "temperature_time_constant_s",
          c.temperature_time_constant_s, "> 0");
  Require(NonNegative(c.orientation_noise_rad), "orientation_noise_rad", c.orientation_noise_rad,
          ">= 0");
  Require(NonNegative(c.gyro_noise_radps), "gyro_noise_radps", c.gyro_noise_radps, ">= 0");
  Require(NonNegative(c.gyro_bias_radps), "gyro_bias_radps", c.gyro_bias_radps, ">= 0");
  Require(NonNegative(c.accel_noise_mps2), "accel_noise_mps2", c.accel_noise_mps2, ">= 0");
  Require(NonNegative(c.accel_bias_mps2), "accel_bias_mps2", c.accel_bias_mps2, ">= 0");
}

double Quantize(double value, double range, int bits) {
  const double steps = std::ldexp(1.0, bits) - 1.0;
  const double low = -0.5 * range;
  const double code = std::round((std::clamp(value, low, -low) - low) / range * steps);
  return low + code * range / steps;
}

SensorModel::SensorModel(const SensorConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  Validate(config_);
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = Noise(config_.gyro_bias_radps);
  for (int i = 0; i < 3; ++i) accel_bias_[i] = Noise(config_.accel_bias_mps2);
}

double SensorModel::Noise(double sigma) { return sigma * normal_(rng_); }

void SensorModel::Sample(const RobotTruth& truth, const model::Vector12& motor_torque,
                         const model::Vector12& temperature_c, double gravity_mps2,
                         std::chrono::nanoseconds stamp, hal::RobotState* state) {
  state->stamp = stamp;
  for (int j = 0; j < model::kNumJoints; ++j) {
    hal::JointState& joint = state->joints[static_cast<std::size_t>(j)];
    joint.position = Quantize(truth.q[j] + Noise(config_.position_noise_rad),
                              config_.position_range_rad, config_.position_bits);
    joint.velocity = Quantize(truth.qd[j] + Noise(config_.velocity_noise_radps),
                              config_.velocity_range_radps, config_.velocity_bits);
    joint.torque = Quantize(motor_torque[j] + Noise(config_.torque_noise_nm),
                            config_.torque_range_nm, config_.torque_bits);
    joint.temperature = temperature_c[j];
    joint.faults = hal::kJointOk;
  }

  const model::Matrix3& R_WB = truth.X_WB.linear();
  const model::Vector3 tilt(Noise(config_.orientation_noise_rad),
                            Noise(config_.orientation_noise_rad),
                            Noise(config_.orientation_noise_rad));
  Eigen::Quaterniond q_WB(R_WB);
  if (tilt.norm() > 0.0)
    q_WB = q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()));
  q_WB.normalize();
  const model::Vector3 w_B = R_WB.transpose() * truth.w_WB;
  // Specific force: what an accelerometer at rest reads is +g upwards.
  const model::Vector3 f_B =
      R_WB.transpose() * (truth.a_WB + model::Vector3(0.0, 0.0, gravity_mps2));
  hal::ImuState& imu = state->imu;
  imu.quaternion_WB = {q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z()};
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    imu.gyro_B[k] = w_B[i] + gyro_bias_[i] + Noise(config_.gyro_noise_radps);
    imu.accel_B[k] = f_B[i] + accel_bias_[i] + Noise(config_.accel_noise_mps2);
  }
  imu.valid = true;
}

}  // namespace surefoot::sim
