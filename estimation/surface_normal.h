#pragma once
/// @file
/// The local surface normal (paper Sec. II-D step 1, after Gehring 2017 and Focchi 2020): the
/// plane fitted through the latest contact position of each foot. Each foot's point is replaced
/// whenever it touches down (and kept while it stays in contact or swings), so that the plane
/// always spans the ground the robot last stood on.

#include <array>

#include "estimation/leg_vectors.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// Plane fit through the latest foot contacts: a value (copyable, no heap).
class SurfaceNormalEstimator {
 public:
  /// Points closer to collinear than this (the smallest singular value of the centred points,
  /// m) leave the normal unchanged.
  static constexpr double kMinSpread = 1e-3;

  /// Forgets every point; the normal is `n_W` (unit, z > 0) until three feet have touched down.
  void Reset(const model::Vector3& n_W = model::Vector3::UnitZ());

  /// Records `p_WF` as the latest contact position of `leg` (call on touch-down, or every cycle
  /// while the foot is in contact). Real-time safe.
  void SetContact(int leg, const model::Vector3& p_WF);

  /// Refits the plane through the recorded points (least squares in the normal direction, via
  /// the smallest eigenvector of their scatter); needs at least three. Real-time safe.
  void Update();

  /// Unit normal in W, pointing up (n.z > 0).
  const model::Vector3& normal_W() const { return normal_W_; }
  /// A point of the plane (the centroid of the recorded contacts), in W.
  const model::Vector3& point_W() const { return point_W_; }
  /// Roll and pitch (rad) of a base frame whose z axis is the normal and whose yaw is `yaw`.
  model::Vector3 CalcRollPitchYaw(double yaw) const;
  bool has_contact(int leg) const { return has_[static_cast<std::size_t>(leg)]; }

 private:
  LegVectors points_ = ZeroLegVectors();
  std::array<bool, model::kNumLegs> has_{};
  model::Vector3 normal_W_ = model::Vector3::UnitZ();
  model::Vector3 point_W_ = model::Vector3::Zero();
};

}  // namespace surefoot::estimation
