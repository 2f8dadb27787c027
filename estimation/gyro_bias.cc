#include "estimation/gyro_bias.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace surefoot::estimation {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream message;
  message << "estimation.gyro_bias." << field << " = " << value << " is out of range: " << range;
  throw std::invalid_argument(message.str());
}

}  // namespace

void Validate(const config::GyroBiasConfig& settings) {
  Require(std::isfinite(settings.window_s) && settings.window_s > 0.0 && settings.window_s <= 60.0,
          "window_s", settings.window_s, "(0, 60] s");
  Require(std::isfinite(settings.gain) && settings.gain >= 0.0 && settings.gain <= 1.0, "gain",
          settings.gain, "[0, 1]");
}

GyroBiasEstimator::GyroBiasEstimator(const config::GyroBiasConfig& settings)
    : settings_(settings) {
  Validate(settings_);
}

void GyroBiasEstimator::Restart(const model::Matrix3& R_WB) {
  R_pred_ = R_WB;
  elapsed_s_ = 0.0;
  started_ = true;
}

model::Vector3 GyroBiasEstimator::Update(double dt_s, const model::Matrix3& R_WB,
                                         const model::Vector3& w_B) {
  const model::Vector3 corrected = w_B - bias_;
  if (!started_ || !(dt_s > 0.0) || !std::isfinite(dt_s)) {
    Restart(R_WB);
    return corrected;
  }
  const model::Vector3 step = corrected * dt_s;
  const double angle = step.norm();
  if (angle > 0.0) R_pred_ = R_pred_ * Eigen::AngleAxisd(angle, step / angle).toRotationMatrix();
  elapsed_s_ += dt_s;
  if (elapsed_s_ >= settings_.window_s) {
    const Eigen::AngleAxisd residual(R_WB.transpose() * R_pred_);
    const model::Vector3 delta = residual.angle() * residual.axis();
    if (delta.allFinite()) {
      bias_ += settings_.gain * delta / elapsed_s_;
      ++windows_;
    }
    Restart(R_WB);
  }
  return corrected;
}

}  // namespace surefoot::estimation
