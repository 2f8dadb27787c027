#pragma once
/// @file
/// The seeded random numbers of the terrain and the elevation map. Written out here (SplitMix64,
/// uniform from the top 53 bits, Box-Muller) rather than taken from <random>'s distributions, whose
/// output the standard leaves to each library: a seed gives the same terrain on every platform.
/// TerrainRng is a value; it allocates nothing and is cheap enough to call per cell.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "sim/terrain_spec.h"

namespace surefoot::sim {

class TerrainRng {
 public:
  explicit TerrainRng(std::uint64_t seed) : state_(seed) {}

  /// SplitMix64 (Steele, Lea, Flood 2014).
  std::uint64_t NextBits() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }
  /// Uniform in [range.min, range.max]; exactly min when min == max.
  double Sample(const Range& range) { return range.min + (range.max - range.min) * Uniform(); }
  /// Uniform integer in [0, n), n > 0.
  int Index(int n) { return static_cast<int>(Uniform() * n); }
  /// Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: log stays finite
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace surefoot::sim
