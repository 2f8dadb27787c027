#pragma once
/// @file
/// `surefoot-sim vfa SCENARIO --at X,Y` (library surefoot::sim_daemon): one look at the Visual
/// Foothold Adaptation on a scenario's terrain, for figures like the paper's Fig. 3 and Fig. 9.
/// The robot is placed standing at (X, Y) (the scenario's start yaw, its seed); the simulated
/// elevation map is ray cast around it (the scenario's elevation_map settings and noise); each
/// leg's next touch-down, one stride's target distance ahead of its foot (gait.target_distance_m),
/// with the base moved by as much, is adapted as the probing walk's SEND step would
/// (daemon::FootholdAdapter, the VFA settings of controller.yaml); and the result is written as
/// JSON (WriteVfaJson): the map around the robot, and per leg the foothold height map with each
/// cell's height and verdict, the reference, the chosen foothold, the safe polygon and its
/// half-spaces. sim/plots/vfa_plot.py draws it.
///
/// Frames: the map's frame is the simulator's world here (the odometry is the ground truth).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "terrain/elevation_map.h"
#include "terrain/vfa.h"

namespace surefoot::sim {

/// What `surefoot-sim vfa` was asked: a value.
struct VfaOptions {
  std::filesystem::path scenario;
  std::array<double, 2> at{0.0, 0.0};  ///< base position (x, y), m in W
  std::optional<std::uint64_t> seed;   ///< the scenario's default if empty
  std::filesystem::path out = "out/vfa.json";
  std::filesystem::path config_dir = "config";
};

/// Parses the arguments after `vfa`. Throws sim::UsageError naming the offending argument.
VfaOptions ParseVfaArguments(const std::vector<std::string>& args);

/// One adaptation for the JSON: the leg's query and its result.
struct VfaLook {
  terrain::FootholdQuery query;
  terrain::FootholdAdaptation adaptation;
};

/// Writes `looks` and the map `map` (its frame's coordinates) as one JSON object; NaN as null.
void WriteVfaJson(const std::string& scenario, std::uint64_t seed, const terrain::ElevationMap& map,
                  const std::vector<VfaLook>& looks, std::ostream& out);

/// The whole `surefoot-sim vfa ...` command: returns the exit code (0 written, 1 a bad file or
/// I/O error, 2 bad arguments), messages on `err`, a one-line summary per leg on `out`.
int RunVfaCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace surefoot::sim
