#include "estimation/contact_detector.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::estimation {

ContactDetector::ContactDetector(const config::EstimationConfig& config)
    : threshold_n_(config.contact_force_threshold_n), required_samples_(config.contact_samples) {
  if (!(std::isfinite(threshold_n_) && threshold_n_ > 0.0)) {
    std::ostringstream message;
    message << "contact detector: estimation.contact_force_threshold_n = " << threshold_n_
            << " is out of range (allowed > 0)";
    throw std::invalid_argument(message.str());
  }
  if (required_samples_ < 1) {
    std::ostringstream message;
    message << "contact detector: estimation.contact_samples = " << required_samples_
            << " is out of range (allowed >= 1)";
    throw std::invalid_argument(message.str());
  }
}

void ContactDetector::Reset(const std::array<bool, model::kNumLegs>& in_contact) {
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    legs_[k] = LegContact{};
    legs_[k].in_contact = in_contact[k];
  }
}

void ContactDetector::Update(const std::array<model::Vector3, model::kNumLegs>& f_WF,
                             const model::Vector3& n_W,
                             const std::array<bool, model::kNumLegs>& planned_stance) {
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    LegContact& state = legs_[k];
    state.normal_force_n = f_WF[k].dot(n_W);
    const bool above = state.normal_force_n > threshold_n_;
    state.touch_down = false;
    state.lift_off = false;
    // A NaN force is not above the threshold: it counts towards no contact.
    if (above != state.in_contact) {
      ++state.samples;
      if (state.samples >= required_samples_) {
        state.in_contact = above;
        state.touch_down = above;
        state.lift_off = !above;
        state.samples = 0;
      }
    } else {
      state.samples = 0;
    }
    state.early = state.in_contact && !planned_stance[k];
    state.missing = !state.in_contact && planned_stance[k];
  }
}

std::array<bool, model::kNumLegs> ContactDetector::contacts() const {
  std::array<bool, model::kNumLegs> result{};
  for (int leg = 0; leg < model::kNumLegs; ++leg) result[static_cast<std::size_t>(leg)] = leg_contact(leg);
  return result;
}

}  // namespace surefoot::estimation
