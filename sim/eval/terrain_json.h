#pragma once
/// @file
/// DIR/terrain.json of a run: the terrain as Terrain::Build made it with the run's seed (the
/// ranges of a scenario are drawn per seed, so only the run knows where each plank, block and
/// rock is), for the plots' top view (sim/plots/surefoot_plots.py) and the suite summary's test
/// of whether a foothold was on rigid ground (sim/eval/summary.h). Written once, before the
/// first step: the undisturbed terrain.
///
///     {"scenario": "planks", "seed": 1,
///      "boxes":   [{"kind": "plank", "centre": [x, y, z], "size": [lx, ly, lz],
///                   "R_WG": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]]}, ...],
///      "spheres": [{"kind": "rock", "centre": [x, y, z], "radius": r}, ...]}
///
/// Frame W (z up, x along the course), metres; R_WG is the box's orientation in W (its columns
/// are the box's axes, along which `size` is measured). `kind`: "static" (ground-fixed: beam,
/// decks, steps, solid blocks), "plank" (tilting), "rock" (loose), "foam" (crushable). The
/// ground plane z = 0 is implied.

#include <cstdint>
#include <filesystem>
#include <string>

#include "sim/terrain.h"

namespace surefoot::sim {

/// Writes `terrain` as it is now to `path`. Throws std::runtime_error naming the path on failure.
void WriteTerrainJson(const Terrain& terrain, const std::string& scenario, std::uint64_t seed,
                      const std::filesystem::path& path);

}  // namespace surefoot::sim
