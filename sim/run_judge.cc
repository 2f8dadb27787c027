#include "sim/run_judge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace surefoot::sim {
namespace {

constexpr std::size_t kHeightCause = 0;
constexpr std::size_t kTiltCause = 1;
constexpr std::size_t kTrunkCause = 2;
constexpr std::size_t kFirstThighCause = 3;

std::string Printf(const char* format, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b);
  return buffer;
}

}  // namespace

RunJudge::RunJudge(const EvaluationConfig& config, double robot_weight_n)
    : config_(config), weight_n_(robot_weight_n) {}

int RunJudge::legs_trapped() const {
  std::array<bool, model::kNumLegs> seen{};
  for (const TrapEpisode& t : traps_) seen[static_cast<std::size_t>(t.leg)] = true;
  return static_cast<int>(std::count(seen.begin(), seen.end(), true));
}

void RunJudge::Cause(int index, bool holds, double time_s, const std::string& cause,
                     const std::string& detail) {
  const auto k = static_cast<std::size_t>(index);
  if (holds && !cause_held_[k]) fall_events_.push_back(FallEvent{time_s, cause, detail});
  cause_held_[k] = holds;
}

void RunJudge::Observe(double time_s, double dt_s, const RobotTruth& truth, double height_m) {
  // Resting links: first-order low-pass of the upward terrain force, exact for a constant input
  // over the cycle.
  const double alpha = 1.0 - std::exp(-dt_s / config_.fall_rest_time_constant_s);
  const auto up = [](const model::Vector3& f) { return std::max(0.0, f.z()); };
  trunk_rest_n_ += alpha * (up(truth.f_WTrunk) - trunk_rest_n_);
  const double rest_limit_n = config_.fall_rest_weight_share * weight_n_;

  const double tilt_deg =
      std::acos(std::clamp(truth.X_WB.linear()(2, 2), -1.0, 1.0)) * 180.0 / std::numbers::pi;
  const bool was_fallen = fallen_;
  // Only the text of a cause that starts is formatted.
  const bool low = height_m < config_.fall_min_height_m;
  Cause(kHeightCause, low, time_s, "height",
        low && !cause_held_[kHeightCause]
            ? Printf("base %.3f m over the terrain (limit %.3f m)", height_m,
                     config_.fall_min_height_m)
            : std::string());
  const bool tilted = tilt_deg > config_.fall_max_tilt_deg;
  Cause(kTiltCause, tilted, time_s, "tilt",
        tilted && !cause_held_[kTiltCause]
            ? Printf("trunk tilted %.1f deg from vertical (limit %.1f deg)", tilt_deg,
                     config_.fall_max_tilt_deg)
            : std::string());
  const bool trunk_rests = trunk_rest_n_ > rest_limit_n;
  Cause(kTrunkCause, trunk_rests, time_s, "trunk_on_terrain",
        trunk_rests && !cause_held_[kTrunkCause]
            ? Printf("trunk carries %.0f %% of the weight (limit %.0f %%)",
                     100.0 * trunk_rest_n_ / weight_n_, 100.0 * config_.fall_rest_weight_share)
            : std::string());
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const auto thigh = static_cast<std::size_t>(LegPart::kThigh);
    thigh_rest_n_[k] += alpha * (up(truth.f_WPart[k][thigh]) - thigh_rest_n_[k]);
    const bool rests = thigh_rest_n_[k] > rest_limit_n;
    const std::size_t cause = kFirstThighCause + k;
    Cause(static_cast<int>(cause), rests, time_s, "thigh_on_terrain",
          rests && !cause_held_[cause]
              ? std::string(model::LegName(leg)) +
                    Printf(" thigh carries %.0f %% of the weight (limit %.0f %%)",
                           100.0 * thigh_rest_n_[k] / weight_n_,
                           100.0 * config_.fall_rest_weight_share)
              : std::string());
  }
  fallen_ = std::find(cause_held_.begin(), cause_held_.end(), true) != cause_held_.end();
  if (fallen_ && !was_fallen) ++falls_;

  const double gap = config_.episode_merge_gap_s;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    // Hip, thigh and calf contacts with the terrain.
    for (const LegPart part : {LegPart::kHip, LegPart::kThigh, LegPart::kCalf}) {
      const auto p = static_cast<std::size_t>(part);
      if (truth.part_contacts[k][p] <= 0) continue;
      PartContactRecord& r = parts_[k][p];
      if (r.first_s < 0.0) r.first_s = time_s;
      if (r.last_s < 0.0 || time_s - r.last_s > gap + 0.5 * dt_s) ++r.episodes;
      r.last_s = time_s;
      r.contact_s += dt_s;
      r.max_force_n = std::max(r.max_force_n, truth.f_WPart[k][p].norm());
    }
    // Trappings beneath planks.
    const PlankOnLeg& on = truth.plank_on_leg[k];
    int& open = open_trap_[k];
    if (open >= 0 && time_s - traps_[static_cast<std::size_t>(open)].end_s > gap + 0.5 * dt_s) {
      open = -1;  // ended more than the gap ago
    }
    if (on.plank < 0 || on.force_n < config_.trap_min_force_n) continue;
    if (open >= 0 && traps_[static_cast<std::size_t>(open)].plank != on.plank) open = -1;
    if (open < 0) {
      traps_.push_back(TrapEpisode{leg, on.plank, on.part, time_s, time_s, on.force_n});
      open = static_cast<int>(traps_.size()) - 1;
    }
    TrapEpisode& t = traps_[static_cast<std::size_t>(open)];
    t.end_s = time_s;
    if (on.force_n > t.max_force_n) {
      t.max_force_n = on.force_n;
      t.part = on.part;
    }
  }
}

}  // namespace surefoot::sim
