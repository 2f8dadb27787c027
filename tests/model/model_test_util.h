#pragma once
// Shared fixtures of the model tests: the project's URDF, seeded random states, and moving a
// configuration along a generalized velocity (for finite differences).

#include <cmath>
#include <random>
#include <string>

#include "model/algorithms.h"
#include "model/robot_model.h"
#include "tests/testing/aliengo.h"

namespace surefoot::model::testing {

using surefoot::testing::Aliengo;
using surefoot::testing::AliengoUrdfPath;

/// Joint angles uniform within the joint limits.
inline Vector12 RandomJoints(const RobotModel& model, std::mt19937& rng) {
  Vector12 q;
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimits& limits = model.joint_limits(j);
    q[j] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(rng);
  }
  return q;
}

/// A random base pose (uniform rotation, position within a metre) and joints within limits.
inline Configuration RandomConfiguration(const RobotModel& model, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Configuration config;
  const Eigen::Quaterniond rotation(normal(rng), normal(rng), normal(rng), normal(rng));
  config.X_WB.linear() = rotation.normalized().toRotationMatrix();
  config.X_WB.translation() = Vector3(normal(rng), normal(rng), normal(rng)).cwiseMin(1.0).cwiseMax(-1.0);
  config.q = RandomJoints(model, rng);
  return config;
}

inline Vector18 RandomVector18(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Vector18 v;
  for (int i = 0; i < kNumDofs; ++i) v[i] = normal(rng);
  return v;
}

/// The configuration reached from `config` after time `t` at constant generalized velocity v:
/// the base moves with the twist (v_B, w_B) expressed in B (p += R v_B t, R <- R exp(w_B t)).
/// Its derivative at t = 0 is v in Surefoot's convention, which is all a finite difference needs.
inline Configuration Move(const Configuration& config, const Vector18& v, double t) {
  Configuration moved = config;
  const Vector3 v_B = v.head<3>();
  const Vector3 w_B = v.segment<3>(3);
  moved.X_WB.translation() += config.X_WB.linear() * v_B * t;
  if (w_B.norm() > 0.0) {
    moved.X_WB.linear() = config.X_WB.linear() * Eigen::AngleAxisd(w_B.norm() * t, w_B.normalized()).toRotationMatrix();
  }
  moved.q += v.tail<12>() * t;
  return moved;
}

}  // namespace surefoot::model::testing
