#pragma once
/// @file
/// The gyro's constant bias, learned from the IMU's own attitude.
///
/// The IMU reports an attitude that does not drift in roll and pitch (gravity-aided; the
/// simulator's is the true attitude plus white noise, sim/sensors.cc) and a rate with a bias.
/// The base state filter uses the rate in the stance feet's no-slip constraint,
/// v_WB = -R_WB (w_B x p_BF + J_BF qd): a bias b turns into a base velocity error b x p_BF, about
/// 0.45 m x b sideways for a roll-rate bias (2 mm/s for 5e-3 rad/s), which the filter integrates
/// into a drift of its position and of every foothold it stores (4 cm in 100 s measured on the
/// plank field with the simulator's bias; 1 mm without it).
///
/// Over a window of window_s, the estimator integrates the corrected rate from the attitude
/// measured at the window's start, R_pred = R_0 prod exp((w_i - b_hat) dt), and compares it with
/// the attitude measured at the window's end: R_end^T R_pred = exp((b - b_hat) T) to first order,
/// so b_hat moves by gain x log(R_end^T R_pred) / T. The noise of the two attitudes, divided by T,
/// and averaged over 1 / gain windows, bounds what is left (1e-4 rad/s here). Plain data, no heap.

#include "config/controller_config.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// Throws std::invalid_argument naming the field for a window or gain out of range.
void Validate(const config::GyroBiasConfig& settings);

class GyroBiasEstimator {
 public:
  explicit GyroBiasEstimator(const config::GyroBiasConfig& settings = {});

  /// Starts a new window at the measured attitude R_WB; the bias learned so far is kept (it is
  /// the sensor's). Real-time safe.
  void Restart(const model::Matrix3& R_WB);
  /// One sample, `dt_s` after the last one: the measured attitude and rate. Returns the rate less
  /// the bias learned so far. Real-time safe.
  model::Vector3 Update(double dt_s, const model::Matrix3& R_WB, const model::Vector3& w_B);

  const model::Vector3& bias() const { return bias_; }
  int windows() const { return windows_; }

 private:
  config::GyroBiasConfig settings_;
  model::Vector3 bias_ = model::Vector3::Zero();
  model::Matrix3 R_pred_ = model::Matrix3::Identity();
  double elapsed_s_ = 0.0;
  bool started_ = false;
  int windows_ = 0;
};

}  // namespace surefoot::estimation
