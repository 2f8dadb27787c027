#pragma once
/// @file
/// A simulation scenario (config/scenarios/*.yaml): the terrain, where the robot starts, where the
/// course ends, how long a run may last, and the simulated elevation map's settings. Loaded and
/// validated like the configuration (config/yaml_reader.h): every key is required, every value is
/// checked against its type and range, unknown keys are refused, and each refusal names the file,
/// line, key path, value and what is allowed, e.g.
///
///     planks.yaml:31: terrain.spring_preload.min: min > max: got 60 > 40, allowed min <= max
///
/// Ranged parameters are written either as a number or as `{min: a, max: b}`; Terrain::Build
/// draws them with the run's seed. The files' comments document every key.

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/elevation_map_settings.h"
#include "sim/terrain_spec.h"

namespace surefoot::sim {

/// Where the robot's base starts, in W: (x, y) and heading (yaw about z, rad). Its height is the
/// world's to choose: the terrain's NominalHeightAt(x, y) plus the robot's standing height.
struct StartPose {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad, 0 = facing +x (along the course)
};

/// One request for the WBC's three-leg stance (`surefoot-sim run --controller wbc`; the daemon
/// controller refuses a scenario that has any): lift the foot of `leg`, hold it up, put it down.
struct FootLift {
  int leg = 0;                          ///< 0..3 (FR, FL, RR, RL)
  std::chrono::nanoseconds start{0};    ///< simulated time of the request (later if the WBC
                                        ///< is not standing yet, or still busy with the last)
  std::chrono::nanoseconds hold{0};     ///< time the foot is held up before it is put down
};

/// The operator's walk of a run with the daemon controller (as `surefootctl walk --dir X,Y`
/// would command it): given at `start`, or once the robot stands if later.
struct ScenarioWalk {
  std::chrono::nanoseconds start{0};          ///< simulated time of the command
  std::array<double, 2> direction_B{1.0, 0.0};  ///< unit, in the base heading frame (x forward)
  /// Optional key `probe` (default true): the paper's probing walk; false: the MPC-only
  /// baseline (`walk --no-probe`).
  bool probe = true;
};

/// One scenario: a value.
struct Scenario {
  std::string name;                          ///< for logs and metrics
  std::filesystem::path file;                ///< where it was read from (empty for ParseScenario)
  std::uint64_t default_seed = 1;            ///< the seed of a run that names none
  std::chrono::nanoseconds duration{0};      ///< longest run, simulated time
  double course_length = 0.0;                ///< m, the goal: the base reaching x >= this
  StartPose start;
  ElevationMapSettings elevation_map;
  TerrainSpec terrain;                       ///< includes the surfaces' friction
  /// Optional key `foot_lifts`: in order of start (non-decreasing), each before the run's end;
  /// empty when absent.
  std::vector<FootLift> foot_lifts;
  /// Optional key `walk`: the operator's walk (daemon controller); absent: the robot stands.
  std::optional<ScenarioWalk> walk;
};

/// Reads and validates a scenario file. Throws config::ConfigError (a std::runtime_error) with
/// file, line, key path, value and allowed range for anything wrong or unknown in it, and when
/// the file is missing. A scenario it returns always builds (Terrain::Build does not throw).
Scenario LoadScenario(const std::filesystem::path& file);

/// The same from YAML text; `source_name` stands for the file in messages.
Scenario ParseScenario(std::string_view text, std::string source_name);

}  // namespace surefoot::sim
