#pragma once
/// @file
/// Contact detection (paper Sec. II-D step 4): a foot is in contact once its estimated normal
/// force has been above a threshold for N successive samples (default 3), which keeps impact
/// oscillations and noise from making false contacts; it is out of contact once the force has
/// been below the threshold for N successive samples. Against the plan (which legs are meant to
/// be in stance) it reports what the probing state machine needs: an early contact (contact while
/// the leg is meant to swing) and a missing contact (no contact while it is meant to stand).

#include <array>
#include <cstdint>

#include "config/controller_config.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// What one leg's detector says after an Update: a value.
struct LegContact {
  bool in_contact = false;   ///< debounced contact state
  bool touch_down = false;   ///< became in contact in this Update
  bool lift_off = false;     ///< left contact in this Update
  bool early = false;        ///< in contact while the plan has the leg in swing
  bool missing = false;      ///< not in contact while the plan has the leg in stance
  double normal_force_n = 0.0;  ///< the force along the normal that was tested, N
  int samples = 0;           ///< successive samples that disagree with in_contact so far
};

/// Debounced threshold detector for the four feet: a value (copyable, no heap).
class ContactDetector {
 public:
  /// Uses contact_force_threshold_n (> 0) and contact_samples (>= 1) of `config`. Throws
  /// std::invalid_argument naming the field and value when out of range.
  explicit ContactDetector(const config::EstimationConfig& config);

  /// Forgets the history; every leg starts as `in_contact` (e.g. all true for a robot that
  /// starts standing).
  void Reset(const std::array<bool, model::kNumLegs>& in_contact);

  /// One sample: `f_WF` the estimated ground reaction forces in W (N), `n_W` the unit surface
  /// normal in W, `planned_stance` which legs the plan has in stance. Real-time safe.
  void Update(const std::array<model::Vector3, model::kNumLegs>& f_WF, const model::Vector3& n_W,
              const std::array<bool, model::kNumLegs>& planned_stance);

  const LegContact& leg(int leg) const { return legs_[static_cast<std::size_t>(leg)]; }
  bool in_contact(int leg) const { return leg_contact(leg); }
  /// Contact states of all four legs.
  std::array<bool, model::kNumLegs> contacts() const;
  double threshold_n() const { return threshold_n_; }
  int required_samples() const { return required_samples_; }

 private:
  bool leg_contact(int leg) const { return legs_[static_cast<std::size_t>(leg)].in_contact; }

  double threshold_n_;
  int required_samples_;
  std::array<LegContact, model::kNumLegs> legs_{};
};

}  // namespace surefoot::estimation
