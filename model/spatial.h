#pragma once
/// @file
/// Spatial (6D) algebra in Featherstone's sense, with the (linear; angular) order of Pinocchio so
/// that the base block of the generalized velocity is a spatial motion as it stands.
/// A motion m = (v; w): w the angular velocity, v the velocity of the point at the frame origin.
/// A force f = (f; n): n the moment about the frame origin. All inline, fixed size, no allocation.
///
/// Transforms are given as the pose X_PC of a child frame C in a parent frame P (rotation R_PC,
/// origin p_PC). Featherstone's ^C X_P (motion, P -> C coordinates) is MotionToChild and its dual
/// ^P X_C^* (force, C -> P coordinates) is ForceToParent.

#include "model/robot_model.h"

namespace surefoot::model::spatial {

/// [a]x, the matrix of a x (.).
inline Matrix3 Skew(const Vector3& a) {
  Matrix3 s;
  s << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return s;
}

/// m1 x m2 (Featherstone's crm(m1) m2).
inline Vector6 CrossMotion(const Vector6& m1, const Vector6& m2) {
  const Vector3 v = m1.head<3>();
  const Vector3 w = m1.tail<3>();
  Vector6 out;
  out.head<3>() = w.cross(m2.head<3>()) + v.cross(m2.tail<3>());
  out.tail<3>() = w.cross(m2.tail<3>());
  return out;
}

/// m x* f (Featherstone's crf(m) f).
inline Vector6 CrossForce(const Vector6& m, const Vector6& f) {
  const Vector3 v = m.head<3>();
  const Vector3 w = m.tail<3>();
  Vector6 out;
  out.head<3>() = w.cross(f.head<3>());
  out.tail<3>() = w.cross(f.tail<3>()) + v.cross(f.head<3>());
  return out;
}

/// ^C X_P m_P: a motion in P coordinates expressed in C coordinates.
inline Vector6 MotionToChild(const Isometry3& X_PC, const Vector6& m_P) {
  const Matrix3 R_CP = X_PC.linear().transpose();
  const Vector3 w_P = m_P.tail<3>();
  Vector6 m_C;
  m_C.head<3>() = R_CP * (m_P.head<3>() + w_P.cross(X_PC.translation()));
  m_C.tail<3>() = R_CP * w_P;
  return m_C;
}

/// ^P X_C^* f_C: a force in C coordinates expressed in P coordinates.
inline Vector6 ForceToParent(const Isometry3& X_PC, const Vector6& f_C) {
  const Vector3 f_P = X_PC.linear() * f_C.head<3>();
  Vector6 out;
  out.head<3>() = f_P;
  out.tail<3>() = X_PC.linear() * f_C.tail<3>() + X_PC.translation().cross(f_P);
  return out;
}

/// ^C X_P as a 6x6 matrix (its transpose is ^P X_C^*).
inline Matrix6 MotionTransformToChild(const Isometry3& X_PC) {
  const Matrix3 R_CP = X_PC.linear().transpose();
  Matrix6 X;
  X.topLeftCorner<3, 3>() = R_CP;
  X.topRightCorner<3, 3>() = -R_CP * Skew(X_PC.translation());
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = R_CP;
  return X;
}

/// The 6x6 spatial inertia about the body origin: [m 1, -m [c]x; m [c]x, I_c - m [c]x [c]x].
inline Matrix6 SpatialInertiaMatrix(const SpatialInertia& inertia) {
  const double m = inertia.mass;
  const Matrix3 C = Skew(inertia.p_BCm);
  Matrix6 I;
  I.topLeftCorner<3, 3>() = m * Matrix3::Identity();
  I.topRightCorner<3, 3>() = -m * C;
  I.bottomLeftCorner<3, 3>() = m * C;
  I.bottomRightCorner<3, 3>() = inertia.I_BCm - m * C * C;
  return I;
}

/// The pose of a revolute joint's child frame in its parent at angle q: X_PJ * Rot(axis_J, q).
inline Isometry3 JointPose(const Body& body, double q) {
  Isometry3 X_PC = body.X_PJ;
  X_PC.linear() = body.X_PJ.linear() * Eigen::AngleAxisd(q, body.axis_J).toRotationMatrix();
  return X_PC;
}

}  // namespace surefoot::model::spatial
