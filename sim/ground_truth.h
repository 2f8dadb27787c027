#pragma once
/// @file
/// The simulated robot's ground truth: for evaluation and telemetry only, never fed to a
/// controller unless a run asks for it (`surefoot-sim run --truth-to-controller`). Plain values, no
/// simulator header, so that a controller may include it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "model/robot_model.h"

namespace surefoot::sim {

/// The parts of one leg, each with the URDF's collision element of that link (config/aliengo.urdf:
/// hip cylinder, thigh box, calf box, foot sphere; the foot is fixed to the calf body).
enum class LegPart : std::uint8_t { kHip = 0, kThigh = 1, kCalf = 2, kFoot = 3 };
inline constexpr int kNumLegParts = 4;

/// "hip", "thigh", "calf", "foot".
constexpr std::string_view ToString(LegPart part) {
  switch (part) {
    case LegPart::kHip: return "hip";
    case LegPart::kThigh: return "thigh";
    case LegPart::kCalf: return "calf";
    case LegPart::kFoot: return "foot";
  }
  return "unknown";
}

/// A leg trapped beneath a plank, in the last physics step: a value.
///
/// Definition. A leg is trapped beneath a plank when both hold:
///  - some part of the leg is beneath the plank: one of its collision geoms (hip cylinder, thigh
///    or calf box, foot sphere, as the URDF gives them) reaches into the region below the plank's
///    underside inside its outline, i.e. intersects the prism of the plank's outline (its length
///    by its width, inset by Terrain::kBeneathInset = 1 cm so that a link pressed against an edge
///    is not beneath) that runs from the underside 1 m down, in the plank's current (possibly
///    tilted) frame (Terrain::ReachesBeneathPlank, an exact ODE collision test);
///  - and the plank bears on the leg: ODE reports contacts between the plank's box and the leg's
///    geoms (any part, any face of the plank) whose forces on the leg, each along its contact
///    normal, sum to `force_n` > 0.
/// The run is judged with it (sim/run_judge.h): the leg counts as trapped while force_n >=
/// evaluation.trap_min_force_n (config/sim.yaml). A leg beneath a plank that does not touch it,
/// or one pressed by a plank while no part of it is beneath (a calf caught on a plank's edge, a
/// foot on top), is not trapped.
struct PlankOnLeg {
  int plank = -1;                ///< plank index (2 row + side, sim/terrain_spec.h), -1: none
  /// The leg's part beneath the plank (the first of foot, calf, thigh, hip that is)
  LegPart part = LegPart::kFoot;
  double force_n = 0.0;          ///< N, > 0 when plank >= 0; of several planks the largest is kept
};

/// An array of zero vectors (Eigen leaves a default-constructed vector uninitialised).
template <std::size_t N>
std::array<model::Vector3, N> ZeroVectors() {
  std::array<model::Vector3, N> out;
  for (model::Vector3& v : out) v.setZero();
  return out;
}

/// The simulated robot's true state after a step: a value. Frames as in model/robot_model.h.
/// Contact counts and forces are the robot's contacts with the terrain only (contacts of the
/// robot with itself are counted in self_contacts, and in no force).
struct RobotTruth {
  model::Isometry3 X_WB = model::Isometry3::Identity();  ///< trunk (base) frame in W
  model::Vector3 v_WB = model::Vector3::Zero();          ///< velocity of the base origin, in W, m/s
  model::Vector3 w_WB = model::Vector3::Zero();          ///< angular velocity of B, in W, rad/s
  model::Vector3 a_WB = model::Vector3::Zero();  ///< acceleration of the base origin over the
                                                 ///< last step, in W, m/s^2 (gravity excluded)
  model::Vector12 q = model::Vector12::Zero();   ///< joint angles, rad (unwrapped)
  model::Vector12 qd = model::Vector12::Zero();  ///< joint rates, rad/s
  /// Foot centres in W
  std::array<model::Vector3, model::kNumLegs> p_WF = ZeroVectors<model::kNumLegs>();
  /// Contact force on each foot, in W, N
  std::array<model::Vector3, model::kNumLegs> f_WF = ZeroVectors<model::kNumLegs>();
  std::array<int, model::kNumLegs> foot_contacts{};    ///< contact points per foot
  model::Vector3 f_WTrunk = model::Vector3::Zero();    ///< contact force on the trunk, in W, N
  int trunk_contacts = 0;
  /// Terrain contact points per leg and part ([leg][LegPart]); the foot's equal foot_contacts.
  std::array<std::array<int, kNumLegParts>, model::kNumLegs> part_contacts{};
  /// Terrain contact force per leg and part, in W, N ([leg][LegPart]); the foot's equals f_WF.
  std::array<std::array<model::Vector3, kNumLegParts>, model::kNumLegs> f_WPart{
      ZeroVectors<kNumLegParts>(), ZeroVectors<kNumLegParts>(), ZeroVectors<kNumLegParts>(),
      ZeroVectors<kNumLegParts>()};
  /// Per leg, the plank it is trapped beneath, if any (definition at PlankOnLeg).
  std::array<PlankOnLeg, model::kNumLegs> plank_on_leg{};
  int self_contacts = 0;  ///< contact points of the robot with itself
};

}  // namespace surefoot::sim
