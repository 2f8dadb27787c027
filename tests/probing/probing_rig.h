#pragma once
// A kinematic stand-in for the robot, the estimator and the planner around a ProbingMachine, for
// its unit tests and benchmark: feet follow the machine's MotionPlan exactly (stance feet stay,
// the moving foot follows its air segments until it meets the ground), contact is the foot centre
// reaching the ground, the CoM follows the base reference, and the "planner" answers each request
// after a fixed delay with a fixed GRF envelope at the requested foothold. The terrain is level
// ground at z = 0 with regions that are higher or lower (steps, holes) or that give way under a
// pressed foot (the foot then sinks at a set speed while the machine presses).
//
// Nothing here is physics: it exercises the machine's logic with inputs it can reason about.

#include <array>
#include <functional>
#include <limits>

#include "mpc/ocp/swing_trajectory.h"
#include "probing/probing_machine.h"

namespace surefoot::probing::testing {

inline constexpr double kFootRadius = 0.02;
inline constexpr double kBaseHeight = 0.42;  // base z above the ground: legs 0.40 long standing
inline constexpr double kNoGround = -std::numeric_limits<double>::infinity();

// The Aliengo's nominal stance, roughly (FR, FL, RR, RL).
inline ProbingGeometry RigGeometry() {
  ProbingGeometry g;
  g.p_BF_nominal = {Vector3(0.24, -0.14, -0.40), Vector3(0.24, 0.14, -0.40),
                    Vector3(-0.24, -0.14, -0.40), Vector3(-0.24, 0.14, -0.40)};
  g.p_BCm = Vector3::Zero();
  g.foot_radius = kFootRadius;
  return g;
}

inline ProbingSettings RigSettings() {
  ProbingSettings s;  // config/controller.yaml's defaults (config/controller_config.h)
  s.gait.nominal_height_m = kBaseHeight;
  return s;
}

class ProbingRig {
 public:
  /// Ground height (m) at (x, y): 0 by default; kNoGround for a hole.
  std::function<double(double, double)> ground = [](double, double) { return 0.0; };
  /// Ground at (x, y) that stops a foot without its contact flag ever rising (a blocked swing
  /// foot whose push stays under the contact threshold).
  std::function<bool(double, double)> unflagged = [](double, double) { return false; };
  /// Whether ground at (x, y) gives way when pressed.
  std::function<bool(double, double)> collapsible = [](double, double) { return false; };
  double sink_speed_mps = 0.2;       ///< how fast a collapsing foothold drops under the foot
  double planner_delay_s = 0.05;     ///< request to response
  bool planner_fails = false;        ///< answer with an unusable status
  bool planner_silent = false;       ///< never answer
  double dt = 0.01;                  ///< the mpc period
  /// The pressing foot's force follows the hold in progress (the MPC tracking the envelope) and
  /// drops to `released_force_n` once the last hold is over; otherwise every foot in contact
  /// reads 60 N.
  bool press_follows_plan = false;
  double released_force_n = 30.0;
  /// Changes each response before the machine gets it (e.g. a VFA's targets, a TO's touch-down).
  std::function<void(const StrideRequest&, StrideResponse*)> edit_response;

  explicit ProbingRig(const ProbingSettings& settings = RigSettings(),
                      const ProbingGeometry& geometry = RigGeometry())
      : machine_(settings, geometry) {
    const ProbingGeometry g = RigGeometry();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const auto l = static_cast<std::size_t>(leg);
      feet_[l] = Vector3(0.5, 0.0, kBaseHeight) + g.p_BF_nominal[l];
      feet_[l].z() = kFootRadius;
      contact_[l] = true;
    }
  }

  ProbingMachine& machine() { return machine_; }
  double t() const { return t_; }
  const std::array<Vector3, kNumLegs>& feet() const { return feet_; }
  /// Moves a stance foot (to fake a collapse under a stance leg).
  void DisplaceFoot(int leg, const Vector3& d) { feet_[static_cast<std::size_t>(leg)] += d; }

  ProbingInput Input() const {
    ProbingInput in;
    in.t = t_;
    in.p_WF = feet_;
    in.in_contact = contact_;
    const MotionPlan& m = machine_.motion();
    const double T = m.t_base_end - m.t_base_begin;
    const double s = T > 0.0 ? std::clamp((t_ - m.t_base_begin) / T, 0.0, 1.0) : 1.0;
    const Vector6 pose = m.base_begin + s * (m.base_end - m.base_begin);
    in.base_pose = pose;
    if (!started_) {
      in.base_pose.setZero();
      in.base_pose.head<3>() = Vector3(0.5, 0.0, kBaseHeight);
    }
    in.p_WCm = in.base_pose.head<3>();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const auto l = static_cast<std::size_t>(leg);
      in.f_WF[l] = contact_[l] ? Vector3(0.0, 0.0, 60.0) : Vector3::Zero();
      if (press_follows_plan && contact_[l] && leg == m.support_leg && m.num_forces > 0 &&
          t_ >= m.forces[0].t_begin) {
        in.f_WF[l] = Vector3(0.0, 0.0, released_force_n);
        for (int i = 0; i < m.num_forces; ++i) {
          const mpc::ProbingForceSegment& seg = m.forces[static_cast<std::size_t>(i)];
          if (t_ >= seg.t_begin && t_ < seg.t_end) in.f_WF[l] = seg.f_W;
        }
      }
      // The hip is at the base's height: 0.40 m of leg standing, more as the foot goes lower.
      in.extension_m[l] = in.base_pose[2] - feet_[l].z();
    }
    in.normal_W = Vector3::UnitZ();
    in.plane_point_W = Vector3(0.0, 0.0, kFootRadius);
    return in;
  }

  void Start(const Vector2& direction = Vector2::UnitX()) {
    machine_.Start(Input(), direction);
    started_ = true;
  }

  /// One mpc period: the machine's step, then the world moves by dt.
  void Step() {
    // The planner.
    const StrideRequest& request = machine_.request();
    if (request.id != pending_.id) {
      pending_ = request;
      respond_at_ = t_ + planner_delay_s;
    }
    const StrideResponse* response = nullptr;
    if (pending_.id != 0 && t_ >= respond_at_ && !planner_silent) {
      response_ = MakeResponse(pending_);
      response = &response_;
    }
    machine_.Step(Input(), response);
    t_ += dt;
    MoveFeet();
  }

  /// Steps until `done` holds or `timeout_s` of machine time passes; returns whether it held.
  template <typename Predicate>
  bool RunUntil(Predicate done, double timeout_s) {
    const double end = t_ + timeout_s;
    while (t_ < end) {
      Step();
      if (done()) return true;
    }
    return false;
  }

  /// The fixed envelope every response carries: min/max x, y, z (N, on the robot).
  static std::array<Vector3, kNumEnvelopeForces> EnvelopeForces() {
    return {Vector3(-8.0, 0.0, 70.0), Vector3(9.0, 1.0, 80.0), Vector3(0.0, -6.0, 75.0),
            Vector3(1.0, 7.0, 72.0), Vector3(2.0, 0.0, 40.0), Vector3(3.0, 2.0, 120.0)};
  }

 private:
  StrideResponse MakeResponse(const StrideRequest& request) const {
    StrideResponse r;
    r.id = request.id;
    r.status = planner_fails ? mpc::ToStatus::kInfeasible : mpc::ToStatus::kSolved;
    mpc::GrfEnvelope& e = r.result.envelope;
    e.leg = request.leg;
    e.p_WF = request.p_ref_WF[static_cast<std::size_t>(request.leg)];
    const auto forces = EnvelopeForces();
    for (std::size_t i = 0; i < forces.size(); ++i) e.forces[i].f_W = forces[i];
    if (edit_response) edit_response(request, &r);
    return r;
  }

  void MoveFeet() {
    const MotionPlan& m = machine_.motion();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const auto l = static_cast<std::size_t>(leg);
      const double g = ground(feet_[l].x(), feet_[l].y());
      if (leg == m.air_leg && m.num_air > 0) {
        // The foot on its path, stopped by the ground.
        Vector3 p = feet_[l];
        Vector3 v;
        for (int i = 0; i < m.num_air; ++i) {
          const AirSegment& seg = m.air[static_cast<std::size_t>(i)];
          if (t_ >= seg.t_begin && (t_ < seg.t_end || i == m.num_air - 1)) {
            mpc::CalcSwingReference(seg.p_begin, seg.p_end, seg.t_begin, seg.t_end, seg.shape, t_, &p, &v);
          }
        }
        // Contact: a foot that is not rising meets the ground (and stops on it).
        const double g_here = ground(p.x(), p.y());
        const bool rising = p.z() > feet_[l].z() + 1e-9;
        const bool on_ground = !rising && g_here != kNoGround && p.z() <= g_here + kFootRadius;
        if (on_ground) p.z() = g_here + kFootRadius;
        contact_[l] = on_ground && !unflagged(p.x(), p.y());
        feet_[l] = p;
        continue;
      }
      // Standing (or landed and waiting for the machine): a pressed collapsible foothold sinks.
      const bool pressed = leg == m.support_leg && m.num_forces > 0 && t_ >= m.forces[0].t_begin;
      if (pressed && collapsible(feet_[l].x(), feet_[l].y())) feet_[l].z() -= sink_speed_mps * dt;
      contact_[l] = g != kNoGround && !unflagged(feet_[l].x(), feet_[l].y());
    }
  }

  ProbingMachine machine_;
  double t_ = 0.0;
  bool started_ = false;
  std::array<Vector3, kNumLegs> feet_{};
  std::array<bool, kNumLegs> contact_{};
  StrideRequest pending_;
  double respond_at_ = 0.0;
  StrideResponse response_;
};

}  // namespace surefoot::probing::testing
