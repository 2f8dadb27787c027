#pragma once
/// @file
/// Swing-foot references (paper Sec. II-B 3): between lift-off and touch-down the foot follows
/// two quintic splines along the vertical, meeting at the apex at mid-swing (lift-off velocity at
/// the start, zero velocity at the apex, touch-down velocity at the end, zero accelerations at the
/// three knots); horizontally it moves on one quintic with zero velocity and acceleration at both
/// ends.

#include "mpc/ocp/types.h"

namespace surefoot::mpc {

/// p(t) on [0, duration] with given position, velocity and acceleration at both ends. A value.
class QuinticSpline {
 public:
  QuinticSpline() = default;
  /// Precondition: duration > 0.
  QuinticSpline(double duration, double p0, double v0, double a0, double p1, double v1, double a1);
  double Position(double t) const;
  double Velocity(double t) const;
  double Acceleration(double t) const;

 private:
  double c_[6] = {0, 0, 0, 0, 0, 0};
};

/// Shape parameters of a swing (from config::GaitConfig).
struct SwingShape {
  double step_height_m = 0.08;          ///< apex above the midpoint of the lift-off/touch-down line
  double liftoff_velocity_mps = 0.2;    ///< vertical velocity at lift-off
  double touchdown_velocity_mps = -0.2; ///< vertical velocity at touch-down
};

/// Position and velocity (W) of a swing foot at time t in [t_liftoff, t_touchdown] (clamped
/// outside). Precondition: t_touchdown > t_liftoff.
void CalcSwingReference(const Vector3& p_liftoff, const Vector3& p_touchdown, double t_liftoff,
                        double t_touchdown, const SwingShape& shape, double t, Vector3* p_WF,
                        Vector3* v_WF);

}  // namespace surefoot::mpc
