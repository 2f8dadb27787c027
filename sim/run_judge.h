#pragma once
/// @file
/// How a run is judged from the ground truth (sim/ground_truth.h), once per control cycle: falls
/// with their time and cause, legs trapped beneath planks, and the thighs, calves and hips that
/// touch the terrain. The scenario runner (sim/scenario_runner.h) writes what it records into
/// metrics.json; the thresholds are config/sim.yaml's `evaluation` section (EvaluationConfig).
///
/// Falls. A cycle is fallen when any of these causes holds (each cause is recorded when it starts
/// to hold, with the time and a detail line; several may start in one cycle):
///  - "height": the base origin is less than fall_min_height_m above the terrain's nominal height
///    under it (Terrain::NominalHeightAt: planks level, rocks where they were placed);
///  - "tilt": the trunk's z axis is more than fall_max_tilt_deg from the vertical;
///  - "trunk_on_terrain": the trunk rests on the terrain: the upward terrain force on its collision
///    box, low-pass filtered with time constant fall_rest_time_constant_s, exceeds
///    fall_rest_weight_share of the robot's weight;
///  - "thigh_on_terrain": a thigh rests on the terrain by the same rule (the detail names the leg).
/// A fall (falls(), the old summary) is counted when the robot goes from no cause to some cause.
///
/// Trapped legs. A leg is trapped beneath a plank by the definition at PlankOnLeg
/// (sim/ground_truth.h) while the plank bears on it with at least trap_min_force_n. Each trapping
/// is an episode (leg, plank, the part beneath it when the force was largest, start, end, largest
/// force); one that ends and starts again with the same plank within episode_merge_gap_s is the
/// same episode.
///
/// Leg-part contacts. For each leg's hip, thigh and calf: when it first touched the terrain, for
/// how long in all (cycles with at least one contact point, times the cycle), how many episodes
/// (merged like trappings) and the largest contact force.

#include <array>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "sim/ground_truth.h"
#include "sim/sim_config.h"

namespace surefoot::sim {

/// One start of a fall cause: a value.
struct FallEvent {
  double time_s = 0.0;
  std::string cause;   ///< "height", "tilt", "trunk_on_terrain" or "thigh_on_terrain"
  std::string detail;  ///< e.g. "FR thigh carries 31 % of the weight (limit 20 %)"
};

/// One trapping of a leg beneath a plank: a value.
struct TrapEpisode {
  int leg = 0;
  int plank = -1;                 ///< plank index (2 row + side)
  LegPart part = LegPart::kCalf;  ///< the part beneath the plank, at max_force_n
  double start_s = 0.0;
  double end_s = 0.0;             ///< the last cycle it held
  double max_force_n = 0.0;       ///< PlankOnLeg::force_n, N
};

/// Terrain contacts of one leg part over the run: a value.
struct PartContactRecord {
  double first_s = -1.0;      ///< first cycle in contact, -1: never
  double contact_s = 0.0;     ///< cycles in contact times the cycle, s
  int episodes = 0;
  double max_force_n = 0.0;   ///< largest contact force magnitude, N
  double last_s = -1.0;       ///< last cycle in contact (for merging), -1: never
};

/// The judge of one run: an identity (it holds the run's record). Not real-time (it allocates
/// when it records an event).
class RunJudge {
 public:
  /// `config` as validated by LoadSimConfig; `robot_weight_n` > 0 (m g).
  RunJudge(const EvaluationConfig& config, double robot_weight_n);

  /// One control cycle: `time_s` simulated time after it, `dt_s` > 0 the time since the previous
  /// call (the cycle), `truth` after it, `height_m` the base origin over the nominal terrain.
  void Observe(double time_s, double dt_s, const RobotTruth& truth, double height_m);

  /// Whether some fall cause held at the last Observe.
  bool fallen() const { return fallen_; }
  /// Falls counted (starts of a fallen stretch).
  int falls() const { return falls_; }
  const std::vector<FallEvent>& fall_events() const { return fall_events_; }
  /// Trappings, in order of start (the last may still be open: end_s is its latest cycle).
  const std::vector<TrapEpisode>& trap_episodes() const { return traps_; }
  /// Number of legs trapped at least once.
  int legs_trapped() const;
  /// [leg][LegPart] for hip, thigh and calf (the foot's entry stays empty: feet touch by design).
  const std::array<std::array<PartContactRecord, kNumLegParts>, model::kNumLegs>& part_contacts()
      const {
    return parts_;
  }
  /// The filtered upward terrain force on the trunk and on each thigh, N (for tests, telemetry).
  double trunk_rest_force_n() const { return trunk_rest_n_; }
  double thigh_rest_force_n(int leg) const { return thigh_rest_n_[static_cast<std::size_t>(leg)]; }

 private:
  void Cause(int index, bool holds, double time_s, const std::string& cause,
             const std::string& detail);

  EvaluationConfig config_;
  double weight_n_;
  double trunk_rest_n_ = 0.0;
  std::array<double, model::kNumLegs> thigh_rest_n_{};
  // Which causes held at the last cycle: height, tilt, trunk, thigh per leg.
  std::array<bool, 3 + model::kNumLegs> cause_held_{};
  bool fallen_ = false;
  int falls_ = 0;
  std::vector<FallEvent> fall_events_;
  std::vector<TrapEpisode> traps_;
  std::array<int, model::kNumLegs> open_trap_{-1, -1, -1, -1};  // index into traps_, -1: none
  std::array<std::array<PartContactRecord, kNumLegParts>, model::kNumLegs> parts_{};
};

}  // namespace surefoot::sim
