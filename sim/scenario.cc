#include "sim/scenario.h"

#include <algorithm>

#include <climits>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "config/yaml_reader.h"

namespace surefoot::sim {

namespace {

using config::ConfigError;
using config::YamlMap;
using Allowed = config::Range;

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

// A ranged parameter: a number, or {min: a, max: b} with min <= max, both within `allowed`.
Range GetRange(const YamlMap& m, std::string_view key, Allowed allowed) {
  const std::string expected =
      "a number in " + allowed.ToString() + " or {min: a, max: b} with a <= b, both in it";
  std::string found;
  try {
    const double value = m.GetDouble(key, allowed);
    return Range{value, value};
  } catch (const ConfigError& e) {
    if (e.problem() != "wrong type") throw;
    found = e.value();
  }
  std::optional<YamlMap> range;
  try {
    range = m.GetMap(key);
  } catch (const ConfigError&) {
    m.Fail(key, "wrong type", found, expected);
  }
  const double lo = range->GetDouble("min", allowed);
  const double hi = range->GetDouble("max", allowed);
  if (lo > hi) range->Fail("min", "min > max", Num(lo) + " > " + Num(hi), "min <= max");
  return Range{lo, hi};
}

DeckSpec ReadDeck(const YamlMap& m) {
  DeckSpec d;
  d.length_before = m.GetDouble("length_before", {0.0, 10.0});
  d.length_after = m.GetDouble("length_after", {0.0, 10.0});
  d.width = m.GetDouble("width", {0.1, 10.0});
  return d;
}

StepsSpec ReadSteps(const YamlMap& t) {
  StepsSpec s;
  s.start_x = GetRange(t, "start_x", {0.0, 100.0});
  s.width = t.GetDouble("width", {0.1, 10.0});
  s.step_count = t.GetInt("step_count", 1, 50);
  s.step_run = GetRange(t, "step_run", {0.05, 2.0});
  s.step_rise = GetRange(t, "step_rise", {0.0, 0.3});
  s.plateau_length = t.GetDouble("plateau_length", {0.0, 20.0});
  s.rough_start = t.GetDouble("rough_start", {0.0, s.plateau_length});
  s.rough_length = t.GetDouble("rough_length", {0.0, s.plateau_length - s.rough_start});
  s.rough_cell = t.GetDouble("rough_cell", {0.02, 1.0});
  s.rough_height = GetRange(t, "rough_height", {-0.3, 0.3});
  return s;
}

PlankFieldSpec ReadPlanks(const YamlMap& t) {
  PlankFieldSpec s;
  s.start_x = GetRange(t, "start_x", {0.0, 100.0});
  s.rows = t.GetInt("rows", 1, 100);
  s.plank_length = t.GetDouble("plank_length", {0.05, 2.0});
  s.plank_width = t.GetDouble("plank_width", {0.05, 2.0});
  s.plank_thickness = t.GetDouble("plank_thickness", {0.005, 0.2});
  s.plank_mass = GetRange(t, "plank_mass", {0.05, 50.0});
  s.gap = t.GetDouble("gap", {0.0, 0.1});
  s.beam_width = t.GetDouble("beam_width", {.min = 0.0, .max = s.gap + 2.0 * s.plank_width,
                                            .max_exclusive = true});
  s.top_height = t.GetDouble("top_height", {.min = s.plank_thickness, .max = 2.0,
                                            .min_exclusive = true});
  s.spring_stiffness = GetRange(t, "spring_stiffness", {0.0, 1e6});
  s.spring_preload = GetRange(t, "spring_preload", {0.0, 1e4});
  s.spring_damping = GetRange(t, "spring_damping", {0.0, 1e4});
  s.max_tilt = t.GetDouble("max_tilt", {.min = 0.0, .max = 1.5, .min_exclusive = true});
  s.tilted_threshold =
      t.GetDouble("tilted_threshold", {.min = 0.0, .max = s.max_tilt, .min_exclusive = true});
  const int planks = 2 * s.rows;
  for (const double index : t.GetVector("missing", 0, static_cast<std::size_t>(planks),
                                        {0.0, static_cast<double>(planks - 1)})) {
    if (index != std::floor(index)) {
      t.Fail("missing", "not a plank index", Num(index),
             "integers in [0, " + std::to_string(planks - 1) + "] (2 x row + side)");
    }
    if (std::find(s.missing.begin(), s.missing.end(), static_cast<int>(index)) !=
        s.missing.end()) {
      t.Fail("missing", "a plank named twice", Num(index), "each plank index at most once");
    }
    s.missing.push_back(static_cast<int>(index));
  }
  s.missing_share = t.GetDouble("missing_share", {0.0, 1.0});
  s.deck = ReadDeck(t.GetMap("deck"));
  return s;
}

RockFieldSpec ReadRocks(const YamlMap& t) {
  RockFieldSpec s;
  s.start_x = GetRange(t, "start_x", {0.0, 100.0});
  s.length = t.GetDouble("length", {0.1, 50.0});
  s.width = t.GetDouble("width", {0.1, 50.0});
  s.count = t.GetInt("count", 1, 2000);
  s.size = GetRange(t, "size", {0.01, 1.0});
  // Rocks sit one per cell of a grid fine enough for the largest of them, turned any way.
  const double cell = std::numbers::sqrt2 * s.size.max + 0.01;
  const double fit = std::floor(s.length / cell) * std::floor(s.width / cell);
  if (s.count > fit) {
    t.Fail("count", "rocks do not fit the field", std::to_string(s.count),
           "at most " + Num(fit) + " rocks of size up to " + Num(s.size.max) + " m in " +
               Num(s.length) + " x " + Num(s.width) + " m");
  }
  s.mass = GetRange(t, "mass", {0.01, 100.0});
  s.sphere_share = t.GetDouble("sphere_share", {0.0, 1.0});
  s.rolling_damping = t.GetDouble("rolling_damping", {0.0, 1.0});
  return s;
}

FoamFieldSpec ReadFoam(const YamlMap& t) {
  FoamFieldSpec s;
  s.start_x = GetRange(t, "start_x", {0.0, 100.0});
  s.rows = t.GetInt("rows", 1, 100);
  s.cols = t.GetInt("cols", 1, 100);
  s.block_size = t.GetDouble("block_size", {0.02, 2.0});
  s.gap = t.GetDouble("gap", {0.0, 0.5});
  s.height = t.GetDouble("height", {0.01, 2.0});
  s.crushable_share = t.GetDouble("crushable_share", {0.0, 1.0});
  s.crush_threshold = GetRange(t, "crush_threshold", {0.0, 1e5});
  s.crush_window = t.GetDouble("crush_window", {0.001, 1.0});
  s.crush_depth = GetRange(t, "crush_depth", {.min = 0.0, .max = s.height, .min_exclusive = true});
  s.crushed_resistance = t.GetDouble("crushed_resistance", {0.0, 1e4});
  s.block_mass = t.GetDouble("block_mass", {0.01, 100.0});
  s.contact_stiffness = t.GetDouble("contact_stiffness", {1e2, 1e8});
  s.contact_damping = t.GetDouble("contact_damping", {0.0, 1e6});
  s.deck = ReadDeck(t.GetMap("deck"));
  return s;
}

ElevationMapSettings ReadElevationMap(const YamlMap& m) {
  ElevationMapSettings e;
  e.length = m.GetDouble("length", {0.1, 20.0});
  e.width = m.GetDouble("width", {0.1, 20.0});
  e.resolution = m.GetDouble("resolution", {0.005, std::min({1.0, e.length, e.width})});
  constexpr double kMaxCells = 1e6;  // 8 MB of heights, and a bounded ray-casting time
  const double cells = std::round(e.length / e.resolution) * std::round(e.width / e.resolution);
  if (cells > kMaxCells) {
    m.Fail("resolution", "too many cells", Num(cells) + " cells",
           "at most " + Num(kMaxCells) + " cells (length / resolution x width / resolution)");
  }
  e.rate_hz = m.GetDouble("rate_hz", {.min = 0.0, .max = 1000.0, .min_exclusive = true});
  e.noise_stddev = m.GetDouble("noise_stddev", {0.0, 0.5});
  e.rays_per_cell_side = m.GetInt("rays_per_cell_side", 1, 8);
  e.max_height = m.GetDouble("max_height", {.min = 0.0, .max = 5.0, .min_exclusive = true});
  e.max_depth = m.GetDouble("max_depth", {.min = 0.0, .max = 10.0, .min_exclusive = true});
  return e;
}

TerrainSpec ReadTerrain(const YamlMap& t, double friction) {
  enum class Kind { kFlat, kSteps, kPlanks, kRocks, kFoam };
  TerrainSpec spec;
  spec.friction = friction;
  switch (t.GetEnum<Kind>("type", {{"flat", Kind::kFlat},
                                   {"steps", Kind::kSteps},
                                   {"planks", Kind::kPlanks},
                                   {"rocks", Kind::kRocks},
                                   {"foam", Kind::kFoam}})) {
    case Kind::kFlat: spec.field = FlatSpec{}; break;
    case Kind::kSteps: spec.field = ReadSteps(t); break;
    case Kind::kPlanks: spec.field = ReadPlanks(t); break;
    case Kind::kRocks: spec.field = ReadRocks(t); break;
    case Kind::kFoam: spec.field = ReadFoam(t); break;
  }
  return spec;
}

constexpr std::size_t kMaxFootLifts = 64;

std::vector<FootLift> ReadFootLifts(const YamlMap& root, double duration_s) {
  std::vector<FootLift> lifts;
  if (!root.Has("foot_lifts")) return lifts;
  double previous_start = 0.0;
  for (const YamlMap& m : root.GetMapList("foot_lifts", 1, kMaxFootLifts)) {
    FootLift lift;
    lift.leg = m.GetEnum<int>("leg", {{"FR", 0}, {"FL", 1}, {"RR", 2}, {"RL", 3}});
    const double start = m.GetDouble("start", {.min = 0.0, .max = duration_s, .max_exclusive = true});
    if (start < previous_start) {
      m.Fail("start", "before the previous lift's start", Num(start),
             ">= " + Num(previous_start) + " (lifts in order)");
    }
    previous_start = start;
    const double hold = m.GetDouble("hold", {.min = 0.0, .max = 3600.0, .min_exclusive = true});
    lift.start = std::chrono::nanoseconds(std::llround(start * 1e9));
    lift.hold = std::chrono::nanoseconds(std::llround(hold * 1e9));
    lifts.push_back(lift);
  }
  return lifts;
}

std::optional<ScenarioWalk> ReadWalk(const YamlMap& root, double duration_s) {
  if (!root.Has("walk")) return std::nullopt;
  const YamlMap m = root.GetMap("walk");
  ScenarioWalk walk;
  const double start = m.GetDouble("start", {.min = 0.0, .max = duration_s, .max_exclusive = true});
  walk.start = std::chrono::nanoseconds(std::llround(start * 1e9));
  const auto d = m.GetArray<2>("direction", {-1.0, 1.0});
  const double norm = std::hypot(d[0], d[1]);
  if (norm < 0.1) {
    m.Fail("direction", "too short to give a direction",
           "[" + Num(d[0]) + ", " + Num(d[1]) + "]", "a norm >= 0.1");
  }
  walk.direction_B = {d[0] / norm, d[1] / norm};
  walk.probe = m.GetBool("probe", true);
  return walk;
}

Scenario ReadScenario(const YamlMap& root) {
  Scenario s;
  s.name = root.GetString("name");
  s.default_seed = static_cast<std::uint64_t>(root.GetInt("seed", 0, INT_MAX));
  const double duration = root.GetDouble("duration", {.min = 0.0, .max = 86400.0, .min_exclusive = true});
  s.duration = std::chrono::nanoseconds(std::llround(duration * 1e9));
  const YamlMap start = root.GetMap("start");
  s.start.x = start.GetDouble("x", {-100.0, 100.0});
  s.start.y = start.GetDouble("y", {-100.0, 100.0});
  s.start.yaw = start.GetDouble("yaw", {-std::numbers::pi, std::numbers::pi});
  s.course_length = root.GetDouble("course_length", {.min = s.start.x, .max = 200.0,
                                                     .min_exclusive = true});
  const double friction = root.GetDouble("friction", {0.0, 5.0});
  s.elevation_map = ReadElevationMap(root.GetMap("elevation_map"));
  s.terrain = ReadTerrain(root.GetMap("terrain"), friction);
  s.foot_lifts = ReadFootLifts(root, duration);
  s.walk = ReadWalk(root, duration);
  root.Finish();
  return s;
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& file) {
  Scenario s = ReadScenario(config::LoadYamlFile(file));
  s.file = file;
  return s;
}

Scenario ParseScenario(std::string_view text, std::string source_name) {
  return ReadScenario(config::ParseYaml(text, std::move(source_name)));
}

}  // namespace surefoot::sim
