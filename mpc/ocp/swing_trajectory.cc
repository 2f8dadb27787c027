#include "mpc/ocp/swing_trajectory.h"

#include <algorithm>

namespace surefoot::mpc {

QuinticSpline::QuinticSpline(double T, double p0, double v0, double a0, double p1, double v1,
                             double a1) {
  // Standard closed form of the quintic with end conditions (p, v, a) at 0 and T.
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  c_[0] = p0;
  c_[1] = v0;
  c_[2] = 0.5 * a0;
  c_[3] = (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  c_[4] = (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T4);
  c_[5] = (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T5);
}

double QuinticSpline::Position(double t) const {
  return c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
}

double QuinticSpline::Velocity(double t) const {
  return c_[1] + t * (2.0 * c_[2] + t * (3.0 * c_[3] + t * (4.0 * c_[4] + t * 5.0 * c_[5])));
}

double QuinticSpline::Acceleration(double t) const {
  return 2.0 * c_[2] + t * (6.0 * c_[3] + t * (12.0 * c_[4] + t * 20.0 * c_[5]));
}

void CalcSwingReference(const Vector3& p_liftoff, const Vector3& p_touchdown, double t_liftoff,
                        double t_touchdown, const SwingShape& shape, double t, Vector3* p_WF,
                        Vector3* v_WF) {
  const double T = t_touchdown - t_liftoff;
  const double tau = std::clamp(t - t_liftoff, 0.0, T);
  const QuinticSpline phase(T, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
  const double s = phase.Position(tau);
  const double ds = (t - t_liftoff < 0.0 || t - t_liftoff > T) ? 0.0 : phase.Velocity(tau);
  p_WF->head<2>() = p_liftoff.head<2>() + s * (p_touchdown.head<2>() - p_liftoff.head<2>());
  v_WF->head<2>() = ds * (p_touchdown.head<2>() - p_liftoff.head<2>());
  const double half = 0.5 * T;
  const double z_apex = 0.5 * (p_liftoff.z() + p_touchdown.z()) + shape.step_height_m;
  const bool inside = t - t_liftoff >= 0.0 && t - t_liftoff <= T;
  if (tau <= half) {
    const QuinticSpline up(half, p_liftoff.z(), shape.liftoff_velocity_mps, 0.0, z_apex, 0.0, 0.0);
    p_WF->z() = up.Position(tau);
    v_WF->z() = inside ? up.Velocity(tau) : 0.0;
  } else {
    const QuinticSpline down(half, z_apex, 0.0, 0.0, p_touchdown.z(), shape.touchdown_velocity_mps,
                             0.0);
    p_WF->z() = down.Position(tau - half);
    v_WF->z() = inside ? down.Velocity(tau - half) : 0.0;
  }
}

}  // namespace surefoot::mpc
