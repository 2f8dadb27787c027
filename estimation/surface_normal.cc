#include "estimation/surface_normal.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace surefoot::estimation {

void SurfaceNormalEstimator::Reset(const model::Vector3& n_W) {
  has_.fill(false);
  normal_W_ = n_W.normalized();
  point_W_.setZero();
}

void SurfaceNormalEstimator::SetContact(int leg, const model::Vector3& p_WF) {
  points_[static_cast<std::size_t>(leg)] = p_WF;
  has_[static_cast<std::size_t>(leg)] = true;
}

void SurfaceNormalEstimator::Update() {
  int count = 0;
  model::Vector3 centroid = model::Vector3::Zero();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    if (!has_[static_cast<std::size_t>(leg)]) continue;
    centroid += points_[static_cast<std::size_t>(leg)];
    ++count;
  }
  if (count < 3) return;
  centroid /= count;
  model::Matrix3 scatter = model::Matrix3::Zero();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    if (!has_[static_cast<std::size_t>(leg)]) continue;
    const model::Vector3 d = points_[static_cast<std::size_t>(leg)] - centroid;
    scatter.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<model::Matrix3> eigen(scatter);
  // Eigenvalues ascending: the normal is the least-spread direction; the middle one tells
  // whether the points span a plane at all.
  if (eigen.info() != Eigen::Success || std::sqrt(std::max(0.0, eigen.eigenvalues()[1])) < kMinSpread) {
    return;
  }
  model::Vector3 n = eigen.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  normal_W_ = n.normalized();
  point_W_ = centroid;
}

model::Vector3 SurfaceNormalEstimator::CalcRollPitchYaw(double yaw) const {
  // Express the normal in the yawed frame, then z = R_y(pitch) R_x(roll) e_z solves for the angles.
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const model::Vector3 n(c * normal_W_.x() + s * normal_W_.y(), -s * normal_W_.x() + c * normal_W_.y(),
                         normal_W_.z());
  const double pitch = std::atan2(n.x(), n.z());
  const double roll = std::atan2(-n.y(), std::hypot(n.x(), n.z()));
  return {roll, pitch, yaw};
}

}  // namespace surefoot::estimation
