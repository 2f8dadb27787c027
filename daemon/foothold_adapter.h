#pragma once
/// @file
/// The VFA as the probing state machine's SEND step calls it (paper Sec. III-2): the reference
/// footholds of the next stride adapted on the latest elevation map (daemon/map_source.h) by
/// terrain::Adapt (terrain/vfa.h), and each result copied into the stride's touch-down target
/// (mpc::TouchdownTarget: the foothold, the surface normal and the foot-placement half-spaces
/// A p + b >= 0 that the TO and the MPC take with the paper's barrier, mpc.foot_placement).
/// SEND's request goes to the planner thread, which calls AdaptPlan on the stride plan made from
/// it just before the TO solves it (daemon::StridePlannerComponent): the VFA's half a
/// millisecond stays off the mpc thread, and the map's reader is that one thread.
///
/// Blind walks (WalkRequest::use_map false) and a VFA disabled in the configuration adapt nothing:
/// the references stand and no region is set. With the VFA on but no map, or a map too old, the
/// region is the whole plane too (paper Sec. II-B.5); the adapter says so once, when that status
/// begins, and again when it ends.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

#include "config/controller_config.h"
#include "daemon/map_source.h"
#include "model/robot_model.h"
#include "mpc/ocp/plan.h"
#include "terrain/vfa.h"

namespace surefoot::daemon {

/// The VFA's settings from the controller's configuration (terrain.vfa and terrain.map.max_age_s,
/// probing.max_leg_extension_m, gait.step_height_m) and the robot's legs and foot radius (URDF).
/// Throws std::invalid_argument as terrain::ValidateVfaSettings.
terrain::VfaSettings MakeVfaSettings(const config::ControllerConfig& config,
                                     const model::RobotModel& model);

/// Copies one adaptation into a touch-down target: the adapted foothold as the reference
/// p_WF, and with a region its normal and half-spaces (has_region); without one, the whole plane
/// (has_region false) and the target's normal left as it was. Real-time safe.
void ApplyToTouchdown(const terrain::FootholdAdaptation& adaptation, mpc::TouchdownTarget* target);

/// The adapter: an identity (non-copyable). It is the reader of `maps`: call it from one thread
/// only (the planner thread, which adapts SEND's requests). Adapt allocates nothing and takes no
/// lock; it calls `log` (a line for people, not real-time) only when the overall status changes.
class FootholdAdapter {
 public:
  using Log = std::function<void(std::string_view line)>;

  /// `maps` may be null (no map source: every map-aided adaptation is kNoMap) and must outlive
  /// the adapter. `log` empty: stderr, prefixed "surefootd: vfa: ".
  FootholdAdapter(const terrain::VfaSettings& settings, MapSource* maps, Log log = {});
  FootholdAdapter(const FootholdAdapter&) = delete;
  FootholdAdapter& operator=(const FootholdAdapter&) = delete;

  /// Adapts `queries` into out[k] (out.size() >= queries.size()) on the latest map at controller
  /// time `now` (the map stamps' clock); use_map false (a blind walk) gives kDisabled for each.
  /// Returns status().
  terrain::AdaptStatus Adapt(std::span<const terrain::FootholdQuery> queries, bool use_map,
                             std::chrono::nanoseconds now,
                             std::span<terrain::FootholdAdaptation> out);

  /// A stride's swings: the probing leg and the three after it.
  static constexpr int kMaxStrideSwings = 4;

  /// The VFA on a stride plan (probing::MakeStridePlan's): one query per swing (its leg, its
  /// touch-down target as the reference, where it lifts off, the plan's base pose at its
  /// touch-down), adapted as Adapt does at controller time `now`; each adapted result copied
  /// into the swing's target (ApplyToTouchdown); the others, and every one of a blind walk, leave
  /// the target as it was (the reference, the whole plane). The adaptation of swing k is
  /// stride_adaptation(k) until the next call. At most kMaxStrideSwings swings are adapted.
  /// Allocation-free once the status holds (the log line allocates when it changes).
  terrain::AdaptStatus AdaptPlan(bool use_map, std::chrono::nanoseconds now, mpc::Plan* plan);
  int stride_swings() const { return stride_swings_; }
  const terrain::FootholdAdaptation& stride_adaptation(int k) const {
    return stride_out_[static_cast<std::size_t>(k)];
  }

  /// The overall status of the last Adapt: kAdapted if every query was adapted, else the
  /// reason of the first query that was not.
  terrain::AdaptStatus status() const { return status_; }
  const terrain::VfaSettings& settings() const { return settings_; }
  /// Adaptations made so far, by status (index: terrain::AdaptStatus).
  const std::array<std::uint64_t, 7>& counts() const { return counts_; }

 private:
  terrain::VfaSettings settings_;
  terrain::VfaSettings blind_;  // settings_ with enabled = false
  MapSource* maps_;
  Log log_;
  terrain::AdaptStatus status_ = terrain::AdaptStatus::kAdapted;
  bool reported_ = false;
  std::array<std::uint64_t, 7> counts_{};
  std::array<terrain::FootholdQuery, kMaxStrideSwings> stride_queries_{};
  std::array<terrain::FootholdAdaptation, kMaxStrideSwings> stride_out_{};
  int stride_swings_ = 0;
};

}  // namespace surefoot::daemon
