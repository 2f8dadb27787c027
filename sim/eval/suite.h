#pragma once
/// @file
/// An evaluation suite (config/suites/*.yaml): scenarios x seeds x controller variants, run by
/// `surefoot-sim eval` (sim/eval/eval_command.h). Loaded and validated like every other file of
/// the project (config/yaml_reader.h): unknown keys, wrong types and values out of range are
/// refused with file, line, key, value and what is allowed, e.g.
///
///     paper.yaml:9: seeds: out of range: got 0, allowed [1, 10000]
///
/// Each scenario file is loaded and validated as `surefoot-sim run` would load it, so that a bad
/// one is refused before anything runs; a scenario without a `walk` has nothing to cross and is
/// refused. Scenario paths are relative to the suite file's folder, or absolute.
///
/// The run matrix is in a fixed order (scenarios as listed, then variants as listed, then seeds
/// ascending); shard K of N takes the runs whose position p (0-based) has p mod N == K - 1, so
/// each shard is a deterministic, interleaved part of the matrix whatever machine runs it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario_runner.h"

namespace surefoot::sim {

/// One scenario of a suite: a value.
struct SuiteScenario {
  std::string name;                  ///< the suite's label for it (run folders, summary rows)
  std::filesystem::path file;        ///< absolute, normalised
  std::optional<double> duration_s;  ///< simulated seconds at most; the scenario's if empty
  double scenario_duration_s = 0.0;  ///< the scenario file's own duration
  double walk_start_s = 0.0;         ///< the scenario's walk start: crossing times count from it
  double course_length_m = 0.0;      ///< the goal, base x >= this
  std::string terrain;               ///< the terrain type ("planks", "flat", ...)
};

/// A suite: a value.
struct Suite {
  std::string name;                  ///< [A-Za-z0-9_.-]+
  std::filesystem::path file;        ///< as given to LoadSuite
  int seeds = 1;                     ///< seeds first_seed .. first_seed + seeds - 1
  std::uint64_t first_seed = 1;
  std::vector<WalkVariant> variants; ///< each once, in the suite's order
  std::vector<SuiteScenario> scenarios;
};

/// Reads and validates a suite file and every scenario it names. Throws config::ConfigError
/// (file, line, key, value, allowed) for anything wrong in the suite or in one of its scenarios.
Suite LoadSuite(const std::filesystem::path& file);
/// The same from text; relative scenario paths are taken from `folder`.
Suite ParseSuite(std::string_view text, std::string source_name, std::filesystem::path folder);

/// One run of the matrix: a value.
struct SuiteRun {
  int position = 0;          ///< 0-based position in the whole matrix
  int scenario = 0;          ///< index into Suite::scenarios
  WalkVariant variant = WalkVariant::kBaseline;
  std::uint64_t seed = 1;
  /// Its folder relative to the suite's output folder: runs/<scenario>/<variant>/seed-<n>.
  std::filesystem::path dir;
};

/// Part K (1-based) of N of a matrix.
struct Shard {
  int index = 1;
  int count = 1;
};
/// "K/N" with 1 <= K <= N <= 100000. Throws UsageError naming the text otherwise.
Shard ParseShard(std::string_view text);

/// The whole matrix of `suite`, in its fixed order.
std::vector<SuiteRun> MatrixOf(const Suite& suite);
/// The runs of `shard`: those at positions p with p mod shard.count == shard.index - 1.
std::vector<SuiteRun> ShardOf(const std::vector<SuiteRun>& matrix, Shard shard);

}  // namespace surefoot::sim
