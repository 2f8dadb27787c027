#include "mpc/ocp/mode_schedule.h"

#include <sstream>
#include <stdexcept>

namespace surefoot::mpc {

void ModeSchedule::AddSwing(const SwingPhase& phase) {
  std::ostringstream msg;
  if (phase.leg < 0 || phase.leg > 3) {
    msg << "ModeSchedule: swing leg " << phase.leg << " is not in 0..3";
  } else if (!(phase.t_touchdown > phase.t_liftoff)) {
    msg << "ModeSchedule: swing of leg " << phase.leg << " touches down at " << phase.t_touchdown
        << " s, not after its lift-off at " << phase.t_liftoff << " s";
  } else if (num_swings_ >= kMaxSwings) {
    msg << "ModeSchedule: more than " << kMaxSwings << " swings";
  } else {
    for (int i = 0; i < num_swings_; ++i) {
      const SwingPhase& s = swing(i);
      if (s.leg == phase.leg && phase.t_liftoff < s.t_touchdown && s.t_liftoff < phase.t_touchdown) {
        msg << "ModeSchedule: swing of leg " << phase.leg << " on [" << phase.t_liftoff << ", "
            << phase.t_touchdown << ") s overlaps its swing on [" << s.t_liftoff << ", "
            << s.t_touchdown << ") s";
        break;
      }
    }
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  swings_[static_cast<std::size_t>(num_swings_++)] = phase;
}

ContactFlags ModeSchedule::ContactsAt(double t) const {
  ContactFlags c{true, true, true, true};
  for (int i = 0; i < num_swings_; ++i) {
    const SwingPhase& s = swing(i);
    if (t >= s.t_liftoff && t < s.t_touchdown) c[static_cast<std::size_t>(s.leg)] = false;
  }
  return c;
}

int ModeSchedule::FindSwing(int leg, double t) const {
  for (int i = 0; i < num_swings_; ++i) {
    const SwingPhase& s = swing(i);
    if (s.leg == leg && t >= s.t_liftoff && t < s.t_touchdown) return i;
  }
  return -1;
}

int ModeSchedule::FindLastTouchdown(int leg, double t) const {
  int best = -1;
  for (int i = 0; i < num_swings_; ++i) {
    const SwingPhase& s = swing(i);
    if (s.leg == leg && s.t_touchdown <= t && (best < 0 || s.t_touchdown > swing(best).t_touchdown)) {
      best = i;
    }
  }
  return best;
}

std::array<int, 4> CrawlLegOrder(int first_leg) {
  constexpr std::array<int, 4> kLateralSequence{3, 1, 2, 0};  // RL, FL, RR, FR
  std::size_t start = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (kLateralSequence[i] == first_leg) start = i;
  }
  std::array<int, 4> order{};
  for (std::size_t i = 0; i < 4; ++i) order[i] = kLateralSequence[(start + i) % 4];
  return order;
}

ModeSchedule MakeCrawlSchedule(double t_start, double stride_s, double swing_fraction, int first_leg,
                               int num_swings) {
  std::ostringstream msg;
  if (!(stride_s > 0.0)) {
    msg << "MakeCrawlSchedule: stride " << stride_s << " s must be > 0";
  } else if (!(swing_fraction > 0.0 && swing_fraction <= 1.0)) {
    msg << "MakeCrawlSchedule: swing fraction " << swing_fraction << " is not in (0, 1]";
  } else if (first_leg < 0 || first_leg > 3) {
    msg << "MakeCrawlSchedule: first leg " << first_leg << " is not in 0..3";
  } else if (num_swings < 0 || num_swings > ModeSchedule::kMaxSwings) {
    msg << "MakeCrawlSchedule: " << num_swings << " swings, allowed 0.." << ModeSchedule::kMaxSwings;
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  const std::array<int, 4> order = CrawlLegOrder(first_leg);
  const double slot = stride_s / 4.0;
  ModeSchedule schedule;
  for (int j = 0; j < num_swings; ++j) {
    const double slot_begin = t_start + j * slot;
    schedule.AddSwing({order[static_cast<std::size_t>(j % 4)],
                       slot_begin + (1.0 - swing_fraction) * slot, slot_begin + slot});
  }
  return schedule;
}

}  // namespace surefoot::mpc
