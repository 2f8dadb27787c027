#pragma once
/// @file
/// The relaxed log-barrier of one inequality h >= 0 (Feller & Ebenbauer 2017; Grandia et al. 2022,
/// as in OCS2's RelaxedBarrierPenalty):
///   B(h) = -mu ln(h)                                        for h > delta
///   B(h) = -mu ln(delta) + mu/2 (((h - 2 delta)/delta)^2 - 1)  for h <= delta
/// C2-continuous, convex, finite for every h: a violated constraint costs a quadratic instead of
/// infinity, which keeps the SQP well defined. mu weighs the barrier, delta sets how hard it is.

#include <cmath>

#include "config/controller_config.h"

namespace surefoot::mpc {

/// A value. Preconditions (checked by the problem factory): mu > 0, delta > 0.
class RelaxedBarrier {
 public:
  RelaxedBarrier() = default;
  explicit RelaxedBarrier(const config::BarrierParams& params)
      : mu_(params.mu), delta_(params.delta), log_delta_(std::log(params.delta)) {}

  double mu() const { return mu_; }
  double delta() const { return delta_; }

  double Value(double h) const {
    if (h > delta_) return -mu_ * std::log(h);
    const double r = (h - 2.0 * delta_) / delta_;
    return -mu_ * log_delta_ + 0.5 * mu_ * (r * r - 1.0);
  }
  /// dB/dh.
  double Derivative(double h) const {
    if (h > delta_) return -mu_ / h;
    return mu_ * (h - 2.0 * delta_) / (delta_ * delta_);
  }
  /// d2B/dh2 (> 0).
  double SecondDerivative(double h) const {
    if (h > delta_) return mu_ / (h * h);
    return mu_ / (delta_ * delta_);
  }

 private:
  double mu_ = 1.0;
  double delta_ = 1.0;
  double log_delta_ = 0.0;
};

}  // namespace surefoot::mpc
