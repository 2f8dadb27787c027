#include "estimation/contact_estimator.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/Eigenvalues>

namespace surefoot::estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

}  // namespace

bool CalcLegContactForce(const model::Matrix3& J_BF_leg, const model::Vector3& tau_leg,
                         const model::Vector3& h_leg, model::Vector3* f_B) {
  if (!J_BF_leg.allFinite() || !tau_leg.allFinite() || !h_leg.allFinite()) {
    f_B->setConstant(kNaN);
    return false;
  }
  // The smallest singular value is the square root of J^T J's smallest eigenvalue (closed form).
  Eigen::SelfAdjointEigenSolver<model::Matrix3> eigen;
  eigen.computeDirect(J_BF_leg.transpose() * J_BF_leg, Eigen::EigenvaluesOnly);
  const double min_eigenvalue = eigen.eigenvalues()[0];
  if (!(min_eigenvalue >= kMinLegJacobianSingularValue * kMinLegJacobianSingularValue)) {
    f_B->setConstant(kNaN);
    return false;
  }
  *f_B = -J_BF_leg.transpose().partialPivLu().solve(tau_leg - h_leg);
  return true;
}

void CalcContactForces(const std::array<model::Matrix3x18, model::kNumLegs>& J_WC,
                       const model::Matrix3& R_WB, const model::Vector12& tau,
                       const model::Vector18& h, const model::Vector3& n_W,
                       LegContactForces* forces) {
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const int first = model::kJointsPerLeg * leg;
    LegContactForce& out = (*forces)[k];
    const model::Matrix3 J_BC_leg = R_WB.transpose() * J_WC[k].block<3, 3>(0, 6 + first);
    out.valid =
        CalcLegContactForce(J_BC_leg, tau.segment<3>(first), h.segment<3>(6 + first), &out.f_B);
    out.f_W = R_WB * out.f_B;  // NaN stays NaN
    out.normal_force = out.valid ? out.f_W.dot(n_W) : kNaN;
  }
}

std::string_view ToString(ContactReport report) {
  switch (report) {
    case ContactReport::kSwing: return "swing";
    case ContactReport::kEarlyContact: return "early contact";
    case ContactReport::kContact: return "contact";
    case ContactReport::kMissingContact: return "missing contact";
  }
  return "unknown";
}

ContactDetector::ContactDetector(const config::EstimationConfig& config)
    : threshold_n_(config.contact_force_threshold_n), samples_(config.contact_samples) {
  if (!std::isfinite(threshold_n_) || !(threshold_n_ > 0.0)) {
    throw std::invalid_argument("estimation.contact_force_threshold_n is " +
                                FormatDouble(threshold_n_) + " N, must be finite and > 0");
  }
  if (samples_ < 1) {
    throw std::invalid_argument("estimation.contact_samples is " + std::to_string(samples_) +
                                ", must be >= 1");
  }
}

std::array<ContactEvent, model::kNumLegs> ContactDetector::Update(
    const std::array<double, model::kNumLegs>& normal_force) {
  std::array<ContactEvent, model::kNumLegs> events{};
  for (std::size_t leg = 0; leg < legs_.size(); ++leg) {
    LegState& s = legs_[leg];
    const bool over = normal_force[leg] > threshold_n_;  // false for NaN
    if (over == s.in_contact) {
      s.pending = 0;
      continue;
    }
    if (++s.pending < samples_) continue;
    s.in_contact = over;
    s.pending = 0;
    events[leg] = over ? ContactEvent::kTouchDown : ContactEvent::kLiftOff;
  }
  return events;
}

ContactReport ContactDetector::Classify(int leg, bool contact_expected) const {
  const bool contact = in_contact(leg);
  if (contact) return contact_expected ? ContactReport::kContact : ContactReport::kEarlyContact;
  return contact_expected ? ContactReport::kMissingContact : ContactReport::kSwing;
}

void ContactDetector::Reset() { legs_.fill(LegState{}); }

}  // namespace surefoot::estimation
