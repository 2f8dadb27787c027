#pragma once
/// @file
/// Sizes, vector types and the layout of the state and the input of Surefoot's centroidal model
/// (paper Sec. II-B 2, OCS2's centroidal model conventions).
///
/// State x in R^24 (all in the world frame W unless said otherwise):
///   x[0:3]   v_com = h_lin / m, the linear centroidal momentum normalised by the total mass, m/s
///   x[3:6]   h_ang / m, the angular momentum about the CoM normalised by the mass, m^2/s
///   x[6:9]   p_WB, the base (trunk) origin, m
///   x[9:12]  ZYX Euler angles of the base (yaw, pitch, roll), rad: R_WB = Rz(yaw) Ry(pitch) Rx(roll)
///   x[12:24] joint positions q_j in Surefoot's joint order (model/robot_model.h), rad
/// Input u in R^24:
///   u[0:12]  contact forces f_W of the feet FR, FL, RR, RL (3 each, in W, acting on the robot), N
///   u[12:24] joint velocities qd_j, rad/s
/// Normalising the momentum by the mass (OCS2's choice) keeps the state entries of similar size.

#include <Eigen/Core>

namespace surefoot::mpc {

inline constexpr int kStateDim = 24;
inline constexpr int kInputDim = 24;
inline constexpr int kNumFeet = 4;

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Vector4 = Eigen::Vector4d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix3 = Eigen::Matrix3d;
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using InputVector = Eigen::Matrix<double, kInputDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;       ///< d(.)/dx of a state-sized map
using StateInputMatrix = Eigen::Matrix<double, kStateDim, kInputDim>;  ///< d(.)/du of a state-sized map
using InputStateMatrix = Eigen::Matrix<double, kInputDim, kStateDim>;
using InputMatrix = Eigen::Matrix<double, kInputDim, kInputDim>;
using Matrix3x24 = Eigen::Matrix<double, 3, kStateDim>;

/// Offsets of the blocks of x and u (see the file comment).
namespace idx {
inline constexpr int kLinearMomentum = 0;
inline constexpr int kAngularMomentum = 3;
inline constexpr int kBasePosition = 6;
inline constexpr int kBaseEuler = 9;
inline constexpr int kJoints = 12;
inline constexpr int kForces = 0;
inline constexpr int kJointVelocities = 12;
/// Offset of foot `leg`'s force in u.
constexpr int Force(int leg) { return kForces + 3 * leg; }
/// Offset of leg `leg`'s three joint positions in x.
constexpr int LegJoints(int leg) { return kJoints + 3 * leg; }
/// Offset of leg `leg`'s three joint velocities in u.
constexpr int LegJointVelocities(int leg) { return kJointVelocities + 3 * leg; }
}  // namespace idx

}  // namespace surefoot::mpc
