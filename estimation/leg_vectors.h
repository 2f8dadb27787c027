#pragma once
/// @file
/// One 3-vector per leg, zero-initialised. (Eigen leaves a default-constructed vector
/// uninitialised, and `std::array<Vector3, 4> x{}` value-initialises through that constructor, so
/// such members are set with ZeroLegVectors().)

#include <array>

#include "model/robot_model.h"

namespace surefoot::estimation {

using LegVectors = std::array<model::Vector3, model::kNumLegs>;

/// Four zero vectors.
inline LegVectors ZeroLegVectors() {
  LegVectors vectors;
  for (model::Vector3& v : vectors) v.setZero();
  return vectors;
}

}  // namespace surefoot::estimation
