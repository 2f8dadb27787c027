#pragma once
/// @file
/// Which feet touch the ground when: a list of swing phases (leg, lift-off, touch-down), so that
/// any gait fits; Surefoot uses the crawl (one leg at a time, paper Sec. II-B 3).

#include <array>

namespace surefoot::mpc {

using ContactFlags = std::array<bool, 4>;

/// One swing of one leg on [t_liftoff, t_touchdown), absolute times in s.
struct SwingPhase {
  int leg = 0;
  double t_liftoff = 0.0;
  double t_touchdown = 0.0;
};

/// A value with a fixed capacity (no allocation). A foot is in contact at t unless one of its
/// swing phases contains t.
class ModeSchedule {
 public:
  static constexpr int kMaxSwings = 16;

  /// Appends a swing. Throws std::invalid_argument when the leg is not 0..3, when
  /// t_touchdown <= t_liftoff, when it overlaps another swing of the same leg, or when the
  /// schedule already holds kMaxSwings swings (the message names the value).
  void AddSwing(const SwingPhase& phase);
  void Clear() { num_swings_ = 0; }

  int num_swings() const { return num_swings_; }
  const SwingPhase& swing(int i) const { return swings_[static_cast<std::size_t>(i)]; }
  /// Contact flags of the four feet at time t.
  ContactFlags ContactsAt(double t) const;
  /// Index of the swing of `leg` that contains t, or -1.
  int FindSwing(int leg, double t) const;
  /// Index of the last swing of `leg` that ended at or before t, or -1.
  int FindLastTouchdown(int leg, double t) const;

 private:
  std::array<SwingPhase, kMaxSwings> swings_{};
  int num_swings_ = 0;
};

/// The crawl's swing order after a given first leg: the lateral sequence RL, FL, RR, FR (a hind
/// leg, then the front leg on its side), rotated so that it starts with `first_leg`.
std::array<int, 4> CrawlLegOrder(int first_leg);

/// A crawl: `num_swings` legs one after another from t_start, each in a slot of stride / 4; in a
/// slot the four feet stand for (1 - swing_fraction) of it, so that the base can move over the
/// support triangle, then the leg swings. Throws std::invalid_argument for stride <= 0,
/// swing_fraction outside (0, 1], first_leg outside 0..3 or num_swings outside 0..16.
ModeSchedule MakeCrawlSchedule(double t_start, double stride_s, double swing_fraction, int first_leg,
                               int num_swings);

}  // namespace surefoot::mpc
