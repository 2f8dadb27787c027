#include "sim/eval/suite.h"

#include <algorithm>
#include <charconv>
#include <set>
#include <utility>
#include <variant>

#include "config/yaml_reader.h"
#include "sim/scenario.h"

namespace surefoot::sim {
namespace {

using config::ConfigError;
using config::Range;
using config::YamlMap;

bool IsFolderName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-' || c == '.';
         });
}

const char* TerrainName(const TerrainSpec& spec) {
  struct Namer {
    const char* operator()(const FlatSpec&) const { return "flat"; }
    const char* operator()(const StepsSpec&) const { return "steps"; }
    const char* operator()(const PlankFieldSpec&) const { return "planks"; }
    const char* operator()(const RockFieldSpec&) const { return "rocks"; }
    const char* operator()(const FoamFieldSpec&) const { return "foam"; }
  };
  return std::visit(Namer{}, spec.field);
}

SuiteScenario ReadScenario(const YamlMap& m, const std::filesystem::path& folder) {
  SuiteScenario s;
  std::filesystem::path file = m.GetString("file");
  if (file.is_relative()) file = folder / file;
  file = std::filesystem::absolute(file).lexically_normal();
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    m.Fail("file", "no such scenario file", file.string(), "an existing scenario file");
  }
  const Scenario scenario = LoadScenario(file);  // ConfigError names the scenario file's line
  if (!scenario.walk) {
    m.Fail("file", "the scenario has no walk: nothing to cross", file.string(),
           "a scenario with a walk key");
  }
  s.file = file;
  s.name = m.GetString("name", scenario.name);
  if (!IsFolderName(s.name)) {
    m.Fail(m.Has("name") ? "name" : "file", "not usable as a folder name", s.name,
           "letters, digits, '_', '-', '.' (give the scenario a name: key)");
  }
  s.scenario_duration_s = std::chrono::duration<double>(scenario.duration).count();
  s.walk_start_s = std::chrono::duration<double>(scenario.walk->start).count();
  if (m.Has("duration")) {
    s.duration_s = m.GetDouble("duration", {.min = 0.0, .max = 86400.0, .min_exclusive = true});
    if (*s.duration_s <= s.walk_start_s) {
      m.Fail("duration", "ends before the scenario's walk starts",
             config::FormatNumber(*s.duration_s),
             "> " + config::FormatNumber(s.walk_start_s) + " (walk.start of " + file.string() + ")");
    }
  }
  s.course_length_m = scenario.course_length;
  s.terrain = TerrainName(scenario.terrain);
  return s;
}

Suite ReadSuite(const YamlMap& root, const std::filesystem::path& folder) {
  Suite suite;
  suite.file = root.file();
  suite.name = root.GetString("name");
  if (!IsFolderName(suite.name)) {
    root.Fail("name", "not usable as a folder name", suite.name, "letters, digits, '_', '-', '.'");
  }
  suite.seeds = root.GetInt("seeds", 1, 10000);
  suite.first_seed = static_cast<std::uint64_t>(root.GetInt("first_seed", 0, 1'000'000'000, 1));
  const std::vector<std::string> variants =
      root.GetStringList("variants", 1, 3, {"probe-blind", "probe-map", "baseline"});
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const WalkVariant v = *ParseWalkVariant(variants[i]);
    if (std::find(suite.variants.begin(), suite.variants.end(), v) != suite.variants.end()) {
      root.Fail("variants[" + std::to_string(i) + "]", "listed twice", variants[i],
                "each variant once");
    }
    suite.variants.push_back(v);
  }
  const std::vector<YamlMap> scenarios = root.GetMapList("scenarios", 1, 100);
  std::set<std::string> names;
  for (const YamlMap& m : scenarios) {
    suite.scenarios.push_back(ReadScenario(m, folder));
    if (!names.insert(suite.scenarios.back().name).second) {
      m.Fail(m.Has("name") ? "name" : "file", "a second scenario of this name",
             suite.scenarios.back().name, "names unique in the suite (give one a name: key)");
    }
  }
  root.Finish();
  return suite;
}

}  // namespace

Suite ParseSuite(std::string_view text, std::string source_name, std::filesystem::path folder) {
  const YamlMap root = config::ParseYaml(text, std::move(source_name), folder);
  return ReadSuite(root, std::filesystem::absolute(folder));
}

Suite LoadSuite(const std::filesystem::path& file) {
  const YamlMap root = config::LoadYamlFile(file);  // missing or unparsable: ConfigError
  return ReadSuite(root, std::filesystem::absolute(file).parent_path());
}

Shard ParseShard(std::string_view text) {
  Shard shard;
  const std::size_t slash = text.find('/');
  const auto parse = [&](std::string_view part, int* value) {
    const auto result = std::from_chars(part.data(), part.data() + part.size(), *value);
    return !part.empty() && result.ec == std::errc() && result.ptr == part.data() + part.size();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), &shard.index) ||
      !parse(text.substr(slash + 1), &shard.count) || shard.count < 1 || shard.count > 100000 ||
      shard.index < 1 || shard.index > shard.count) {
    throw UsageError("--shard " + std::string(text) + ": not K/N with 1 <= K <= N <= 100000");
  }
  return shard;
}

std::vector<SuiteRun> MatrixOf(const Suite& suite) {
  std::vector<SuiteRun> runs;
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    for (WalkVariant variant : suite.variants) {
      for (int k = 0; k < suite.seeds; ++k) {
        SuiteRun run;
        run.position = static_cast<int>(runs.size());
        run.scenario = static_cast<int>(s);
        run.variant = variant;
        run.seed = suite.first_seed + static_cast<std::uint64_t>(k);
        run.dir = std::filesystem::path("runs") / suite.scenarios[s].name / ToString(variant) /
                  ("seed-" + std::to_string(run.seed));
        runs.push_back(run);
      }
    }
  }
  return runs;
}

std::vector<SuiteRun> ShardOf(const std::vector<SuiteRun>& matrix, Shard shard) {
  std::vector<SuiteRun> part;
  for (const SuiteRun& run : matrix) {
    if (run.position % shard.count == shard.index - 1) part.push_back(run);
  }
  return part;
}

}  // namespace surefoot::sim
