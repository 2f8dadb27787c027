#include "sim/eval/summary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "sim/eval/json.h"

namespace surefoot::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- reading JSON values that may be absent or null ----

bool Present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

double NumberOr(const YAML::Node& node, double fallback = kNaN) {
  if (!Present(node) || !node.IsScalar()) return fallback;
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return fallback;
  }
}

int IntOr(const YAML::Node& node, int fallback = 0) {
  const double value = NumberOr(node);
  return std::isfinite(value) ? static_cast<int>(std::lround(value)) : fallback;
}

std::string StringOr(const YAML::Node& node, std::string fallback = {}) {
  if (!Present(node) || !node.IsScalar()) return fallback;
  return node.Scalar();
}

// The first present field of `names` in `map`.
YAML::Node FirstOf(const YAML::Node& map, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const YAML::Node node = map[name];
    if (Present(node)) return node;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// A count given either as a number or as a list of its items.
int CountOf(const YAML::Node& node) {
  if (!Present(node)) return 0;
  if (node.IsSequence()) return static_cast<int>(node.size());
  return IntOr(node);
}

std::string LastLine(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

// ---- rigid ground under a foothold, from terrain.json ----

struct Surface {
  double top = 0.0;  // m, in W
  bool rigid = true;
};

// The highest terrain surface over (x, y): the top where a vertical line from above first
// enters a box (slab test in the box's frame) or a sphere; the ground plane z = 0 otherwise.
Surface SurfaceAt(const YAML::Node& terrain, double x, double y) {
  Surface best{0.0, true};
  const YAML::Node boxes = terrain["boxes"];
  if (Present(boxes) && boxes.IsSequence()) {
    for (const YAML::Node& box : boxes) {
      std::array<double, 3> c{}, h{};
      std::array<std::array<double, 3>, 3> R{};
      for (std::size_t i = 0; i < 3; ++i) {
        c[i] = NumberOr(box["centre"][i], 0.0);
        h[i] = 0.5 * NumberOr(box["size"][i], 0.0);
        for (std::size_t j = 0; j < 3; ++j) R[i][j] = NumberOr(box["R_WG"][i][j], i == j ? 1 : 0);
      }
      // Line p(t) = (x, y, t): in the box's frame q(t) = R^T (p(t) - c) = a + t b.
      const std::array<double, 3> d{x - c[0], y - c[1], -c[2]};
      double lo = -std::numeric_limits<double>::infinity();
      double hi = std::numeric_limits<double>::infinity();
      bool hit = true;
      for (std::size_t i = 0; i < 3 && hit; ++i) {
        const double a = R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2];
        const double b = R[2][i];
        if (std::abs(b) < 1e-12) {
          hit = std::abs(a) <= h[i];
          continue;
        }
        const double t1 = (-h[i] - a) / b;
        const double t2 = (h[i] - a) / b;
        lo = std::max(lo, std::min(t1, t2));
        hi = std::min(hi, std::max(t1, t2));
      }
      if (hit && lo <= hi && hi > best.top) best = {hi, StringOr(box["kind"]) == "static"};
    }
  }
  const YAML::Node spheres = terrain["spheres"];
  if (Present(spheres) && spheres.IsSequence()) {
    for (const YAML::Node& sphere : spheres) {
      const double dx = x - NumberOr(sphere["centre"][0], 0.0);
      const double dy = y - NumberOr(sphere["centre"][1], 0.0);
      const double r = NumberOr(sphere["radius"], 0.0);
      if (dx * dx + dy * dy > r * r) continue;
      const double top = NumberOr(sphere["centre"][2], 0.0) + std::sqrt(r * r - dx * dx - dy * dy);
      if (top > best.top) best = {top, StringOr(sphere["kind"]) == "static"};
    }
  }
  return best;
}

// The "probing" record of metrics.json (sim/daemon_controller.h, DaemonController::MetricsJson).
// The daemon controller writes one for every walk; only a walk that probed counts as probing.
// The probing log's positions are in the controller's odometry frame, whose origin is the base's
// start (the estimator starts at x = y = 0 facing +x; the scenarios start at yaw 0): they are
// shifted by the start's position in W (metrics.json start_x_m, start_y_m; y 0 where a run's
// metrics predate start_y_m) before the terrain, which is in W, is asked what lies there.
void ReadProbing(const YAML::Node& probing, const std::filesystem::path& terrain_file,
                 double start_x_W, double start_y_W, RunRecord* r) {
  r->probe_walk = StringOr(probing["walk"]);
  if (!r->probe_walk.empty() && r->probe_walk != "probing") return;  // baseline, or no walk
  r->has_probing = true;
  r->probes = IntOr(probing["probes"]);
  r->collapses_detected = IntOr(probing["collapses_detected"]);
  r->alternatives_used = IntOr(probing["alternatives_used"]);
  r->probe_around_failures = IntOr(probing["probe_around_failures"]);
  r->return_safe = IntOr(probing["return_safe"]);
  r->strides = IntOr(probing["strides"]);
  r->records_dropped = IntOr(probing["records_dropped"]);
  r->stop_reason = StringOr(probing["stop_reason"]);
  r->probing_time_s = NumberOr(probing["probing_time_s"]);
  r->walking_time_s = NumberOr(probing["walking_time_s"]);
  r->probing_time_share = NumberOr(FirstOf(probing, {"probing_time_share", "share"}));
  if (!std::isfinite(r->probing_time_share) && std::isfinite(r->probing_time_s) &&
      r->walking_time_s > 0.0) {
    r->probing_time_share = r->probing_time_s / r->walking_time_s;
  }
  const YAML::Node log = probing["log"];
  if (!Present(log) || !log.IsSequence() || log.size() == 0) return;
  YAML::Node terrain;
  try {
    terrain = ReadJsonFile(terrain_file);
  } catch (const std::runtime_error&) {
    return;  // no terrain record: false collapses cannot be told (stays 0)
  }
  for (const YAML::Node& probe : log) {
    if (StringOr(probe["verdict"]) != "collapsed") continue;
    const double x = NumberOr(probe["p_WF"][0]) + start_x_W;
    const double y = NumberOr(probe["p_WF"][1]) + start_y_W;
    if (std::isfinite(x) && std::isfinite(y) && SurfaceAt(terrain, x, y).rigid) {
      ++r->false_collapses;
    }
  }
}

std::string SignalName(int signal) {
  const char* name = sigabbrev_np(signal);
  return name != nullptr ? std::string("SIG") + name : "signal " + std::to_string(signal);
}

// ---- statistics ----

double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double Extreme(const std::vector<double>& values, bool largest) {
  double out = kNaN;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (!std::isfinite(out) || (largest ? v > out : v < out)) out = v;
  }
  return out;
}

// ---- writing ----

std::string Quoted(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + JsonString(items[i]);
  return out + "]";
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string MarkdownCell(std::string text) {
  for (char& c : text) {
    if (c == '|' || c == '\n') c = ' ';
  }
  return text;
}

// The run's own words after its "unavailable: " (the program's prefix dropped).
std::string UnavailableWhy(const std::string& message) {
  const std::size_t at = message.find("unavailable: ");
  return at == std::string::npos ? message : message.substr(at + 13);
}

// ---- reading a summary back ----

std::string Require(const YAML::Node& map, const char* key, const std::filesystem::path& file) {
  const YAML::Node node = map[key];
  if (!Present(node) || !node.IsScalar()) {
    throw std::runtime_error(file.string() + ": " + key + ": missing, not a summary.json of "
                             "surefoot-sim eval");
  }
  return node.Scalar();
}

std::vector<std::string> StringList(const YAML::Node& node) {
  std::vector<std::string> out;
  if (Present(node) && node.IsSequence()) {
    for (const YAML::Node& item : node) out.push_back(StringOr(item));
  }
  return out;
}

RunRecord RecordFromJson(const YAML::Node& n) {
  RunRecord r;
  r.scenario = StringOr(n["scenario"]);
  r.variant = StringOr(n["variant"]);
  r.seed = static_cast<std::uint64_t>(std::max(0.0, NumberOr(n["seed"], 0.0)));
  r.dir = StringOr(n["dir"]);
  r.status = StringOr(n["status"]);
  r.exit_code = IntOr(n["exit_code"], -1);
  r.signal = IntOr(n["signal"], 0);
  r.message = StringOr(n["message"]);
  r.outcome = StringOr(n["outcome"]);
  r.success = Present(n["success"]) && n["success"].as<bool>();
  r.time_s = NumberOr(n["time_s"]);
  r.crossing_time_s = NumberOr(n["crossing_time_s"]);
  r.distance_m = NumberOr(n["distance_m"]);
  r.falls = IntOr(n["falls"]);
  r.fall_cause = StringOr(n["fall_cause"]);
  r.fall_time_s = NumberOr(n["fall_time_s"]);
  r.trapped_legs = IntOr(n["trapped_legs"]);
  r.trapped_feet = IntOr(n["trapped_feet"]);
  r.has_probing = Present(n["has_probing"]) && n["has_probing"].as<bool>();
  r.probe_walk = StringOr(n["probe_walk"]);
  r.probes = IntOr(n["probes"]);
  r.collapses_detected = IntOr(n["collapses_detected"]);
  r.false_collapses = IntOr(n["false_collapses"]);
  r.alternatives_used = IntOr(n["alternatives_used"]);
  r.probe_around_failures = IntOr(n["probe_around_failures"]);
  r.return_safe = IntOr(n["return_safe"]);
  r.strides = IntOr(n["strides"]);
  r.records_dropped = IntOr(n["records_dropped"]);
  r.stop_reason = StringOr(n["stop_reason"]);
  r.probing_time_s = NumberOr(n["probing_time_s"]);
  r.walking_time_s = NumberOr(n["walking_time_s"]);
  r.probing_time_share = NumberOr(n["probing_time_share"]);
  r.real_time_factor = NumberOr(n["real_time_factor"]);
  r.wall_time_s = NumberOr(n["wall_time_s"]);
  return r;
}

}  // namespace

RunRecord ReadRunRecord(const Suite& suite, const SuiteRun& run, const std::filesystem::path& out_dir,
                        const RunExit& exit) {
  const SuiteScenario& scenario = suite.scenarios[static_cast<std::size_t>(run.scenario)];
  RunRecord r;
  r.scenario = scenario.name;
  r.variant = ToString(run.variant);
  r.seed = run.seed;
  r.dir = run.dir.string();
  r.exit_code = exit.exit_code;
  r.signal = exit.signal;
  r.wall_time_s = exit.wall_time_s;
  const std::filesystem::path dir = out_dir / run.dir;
  const std::string last_err = LastLine(dir / "stderr.txt");
  if (exit.exit_code == 3) {
    r.status = "unavailable";
    r.message = last_err;
    return r;
  }
  if (exit.exit_code != 0 && exit.exit_code != 130) {
    r.status = exit.interrupted ? "interrupted" : "error";
    r.message = (exit.signal != 0 ? "killed by " + SignalName(exit.signal)
                                  : "exit code " + std::to_string(exit.exit_code)) +
                (last_err.empty() ? "" : ": " + last_err);
    return r;
  }
  YAML::Node m;
  try {
    m = ReadJsonFile(dir / "metrics.json");
  } catch (const std::runtime_error& error) {
    r.status = "error";
    r.message = std::string("exit code ") + std::to_string(exit.exit_code) + " but " + error.what();
    return r;
  }
  r.outcome = StringOr(m["outcome"]);
  r.status = exit.exit_code == 130 || r.outcome == "interrupted" ? "interrupted" : "ok";
  r.success = r.outcome == "goal_reached";
  r.time_s = NumberOr(m["time_s"]);
  if (r.success) r.crossing_time_s = r.time_s - scenario.walk_start_s;
  r.distance_m = NumberOr(m["distance_m"]);
  r.falls = IntOr(m["falls"]);
  // Tolerant of the fall record's spellings: a first fall's cause, or a list of falls.
  r.fall_cause = StringOr(FirstOf(m, {"fall_cause", "fall_reason"}));
  r.fall_time_s = NumberOr(m["fall_time_s"]);
  const YAML::Node fall_list = FirstOf(m, {"fall_list", "fall_events"});
  if (Present(fall_list) && fall_list.IsSequence() && fall_list.size() > 0) {
    if (r.fall_cause.empty()) r.fall_cause = StringOr(FirstOf(fall_list[0], {"cause", "reason"}));
    if (!std::isfinite(r.fall_time_s)) r.fall_time_s = NumberOr(fall_list[0]["time_s"]);
    r.falls = std::max(r.falls, static_cast<int>(fall_list.size()));
  }
  if (r.falls > 0 && r.fall_cause.empty()) r.fall_cause = "unknown";
  r.trapped_legs = CountOf(FirstOf(m, {"trapped_legs", "legs_trapped", "trapped_feet", "feet_trapped"}));
  r.trapped_feet = CountOf(FirstOf(m, {"trapped_feet", "feet_trapped"}));
  const YAML::Node probing = m["probing"];
  if (Present(probing) && probing.IsMap()) {
    const double start_x = NumberOr(m["start_x_m"], 0.0);
    const double start_y = NumberOr(m["start_y_m"], 0.0);
    ReadProbing(probing, dir / "terrain.json", std::isfinite(start_x) ? start_x : 0.0,
                std::isfinite(start_y) ? start_y : 0.0, &r);
  }
  r.real_time_factor = NumberOr(m["real_time_factor"]);
  if (r.status == "interrupted") r.message = "the suite was interrupted";
  return r;
}

SuiteSummary SummaryOf(const Suite& suite, Shard shard) {
  SuiteSummary s;
  s.suite = suite.name;
  s.suite_file = suite.file.string();
  for (const SuiteScenario& scenario : suite.scenarios) {
    s.scenarios.push_back(scenario.name);
    s.scenario_files.push_back(scenario.file.string());
  }
  for (WalkVariant v : suite.variants) s.variants.push_back(ToString(v));
  s.first_seed = suite.first_seed;
  s.seeds = suite.seeds;
  s.matrix_runs = static_cast<int>(suite.scenarios.size() * suite.variants.size()) * suite.seeds;
  s.shard = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  return s;
}

void Summarize(SuiteSummary* summary) {
  summary->groups.clear();
  for (const std::string& scenario : summary->scenarios) {
    for (const std::string& variant : summary->variants) {
      GroupSummary g;
      g.scenario = scenario;
      g.variant = variant;
      std::vector<double> crossing, distance, probes, share, rtf;
      for (const RunRecord& r : summary->runs) {
        if (r.scenario != scenario || r.variant != variant) continue;
        ++g.runs;
        if (r.status == "unavailable") {
          ++g.unavailable;
          if (g.unavailable_message.empty()) g.unavailable_message = r.message;
          continue;
        }
        ++g.ran;
        if (r.status == "error") ++g.errors;
        if (r.status == "interrupted") ++g.interrupted;
        if (r.success) {
          ++g.successes;
          crossing.push_back(r.crossing_time_s);
        }
        if (r.falls > 0) {
          ++g.falls;
          ++g.fall_causes[r.fall_cause.empty() ? "unknown" : r.fall_cause];
        }
        g.trapped_legs += r.trapped_legs;
        if (r.trapped_legs > 0) ++g.runs_with_trapped_legs;
        g.trapped_feet += r.trapped_feet;
        if (r.status != "error") distance.push_back(r.distance_m);
        if (r.has_probing) {
          ++g.runs_with_probing;
          probes.push_back(r.probes);
          share.push_back(r.probing_time_share);
          if (!r.stop_reason.empty()) ++g.stop_reasons[r.stop_reason];
        }
        g.probes += r.probes;
        g.collapses_detected += r.collapses_detected;
        g.false_collapses += r.false_collapses;
        g.alternatives_used += r.alternatives_used;
        g.probe_around_failures += r.probe_around_failures;
        g.return_safe += r.return_safe;
        g.records_dropped += r.records_dropped;
        rtf.push_back(r.real_time_factor);
      }
      if (g.ran > 0) g.success_rate = static_cast<double>(g.successes) / g.ran;
      g.crossing_time_median_s = Median(crossing);
      g.crossing_time_worst_s = Extreme(crossing, true);
      g.distance_median_m = Median(distance);
      g.distance_min_m = Extreme(distance, false);
      g.probes_per_run_median = Median(probes);
      g.probing_time_share_median = Median(share);
      g.real_time_factor_median = Median(rtf);
      g.real_time_factor_min = Extreme(rtf, false);
      summary->groups.push_back(g);
    }
  }
}

std::string SummaryJson(const SuiteSummary& s) {
  std::ostringstream j;
  j << "{\n";
  j << "  \"suite\": " << JsonString(s.suite) << ",\n";
  j << "  \"suite_file\": " << JsonString(s.suite_file) << ",\n";
  j << "  \"scenarios\": " << Quoted(s.scenarios) << ",\n";
  j << "  \"scenario_files\": " << Quoted(s.scenario_files) << ",\n";
  j << "  \"variants\": " << Quoted(s.variants) << ",\n";
  j << "  \"first_seed\": " << s.first_seed << ",\n";
  j << "  \"seeds\": " << s.seeds << ",\n";
  j << "  \"matrix_runs\": " << s.matrix_runs << ",\n";
  j << "  \"shard\": " << JsonString(s.shard) << ",\n";
  j << "  \"merged_from\": " << Quoted(s.merged_from) << ",\n";
  j << "  \"runs_recorded\": " << s.runs.size() << ",\n";
  j << "  \"missing_runs\": " << s.missing_runs << ",\n";
  j << "  \"wall_time_s\": " << JsonNumber(s.wall_time_s) << ",\n";
  j << "  \"groups\": [";
  for (std::size_t i = 0; i < s.groups.size(); ++i) {
    const GroupSummary& g = s.groups[i];
    j << (i ? ",\n" : "\n") << "    {\"scenario\": " << JsonString(g.scenario)
      << ", \"variant\": " << JsonString(g.variant) << ", \"runs\": " << g.runs
      << ", \"ran\": " << g.ran << ", \"unavailable\": " << g.unavailable
      << ", \"errors\": " << g.errors << ", \"interrupted\": " << g.interrupted
      << ", \"successes\": " << g.successes
      << ", \"success_rate\": " << JsonNumber(g.success_rate) << ",\n     \"falls\": " << g.falls
      << ", \"fall_causes\": {";
    std::size_t k = 0;
    for (const auto& [cause, count] : g.fall_causes)
      j << (k++ ? ", " : "") << JsonString(cause) << ": " << count;
    j << "}, \"trapped_legs\": " << g.trapped_legs
      << ", \"runs_with_trapped_legs\": " << g.runs_with_trapped_legs
      << ", \"trapped_feet\": " << g.trapped_feet
      << ",\n     \"crossing_time_median_s\": " << JsonNumber(g.crossing_time_median_s)
      << ", \"crossing_time_worst_s\": " << JsonNumber(g.crossing_time_worst_s)
      << ", \"distance_median_m\": " << JsonNumber(g.distance_median_m)
      << ", \"distance_min_m\": " << JsonNumber(g.distance_min_m)
      << ",\n     \"runs_with_probing\": " << g.runs_with_probing << ", \"probes\": " << g.probes
      << ", \"probes_per_run_median\": " << JsonNumber(g.probes_per_run_median)
      << ", \"collapses_detected\": " << g.collapses_detected
      << ", \"false_collapses\": " << g.false_collapses
      << ", \"alternatives_used\": " << g.alternatives_used
      << ", \"probe_around_failures\": " << g.probe_around_failures
      << ", \"return_safe\": " << g.return_safe
      << ", \"probing_time_share_median\": " << JsonNumber(g.probing_time_share_median)
      << ", \"records_dropped\": " << g.records_dropped << ", \"stop_reasons\": {";
    k = 0;
    for (const auto& [reason, count] : g.stop_reasons)
      j << (k++ ? ", " : "") << JsonString(reason) << ": " << count;
    j << "}"
      << ",\n     \"real_time_factor_median\": " << JsonNumber(g.real_time_factor_median)
      << ", \"real_time_factor_min\": " << JsonNumber(g.real_time_factor_min)
      << ", \"unavailable_message\": "
      << (g.unavailable_message.empty() ? "null" : JsonString(g.unavailable_message)) << "}";
  }
  j << (s.groups.empty() ? "],\n" : "\n  ],\n");
  j << "  \"runs\": [";
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const RunRecord& r = s.runs[i];
    j << (i ? ",\n" : "\n") << "    {\"scenario\": " << JsonString(r.scenario)
      << ", \"variant\": " << JsonString(r.variant) << ", \"seed\": " << r.seed
      << ", \"dir\": " << JsonString(r.dir) << ", \"status\": " << JsonString(r.status)
      << ", \"exit_code\": " << r.exit_code << ", \"signal\": " << r.signal
      << ", \"message\": " << (r.message.empty() ? "null" : JsonString(r.message))
      << ",\n     \"outcome\": " << (r.outcome.empty() ? "null" : JsonString(r.outcome))
      << ", \"success\": " << (r.success ? "true" : "false")
      << ", \"time_s\": " << JsonNumber(r.time_s)
      << ", \"crossing_time_s\": " << JsonNumber(r.crossing_time_s)
      << ", \"distance_m\": " << JsonNumber(r.distance_m) << ", \"falls\": " << r.falls
      << ", \"fall_cause\": " << (r.fall_cause.empty() ? "null" : JsonString(r.fall_cause))
      << ", \"fall_time_s\": " << JsonNumber(r.fall_time_s)
      << ", \"trapped_legs\": " << r.trapped_legs << ", \"trapped_feet\": " << r.trapped_feet
      << ",\n     \"has_probing\": " << (r.has_probing ? "true" : "false")
      << ", \"probe_walk\": " << (r.probe_walk.empty() ? "null" : JsonString(r.probe_walk))
      << ", \"probes\": " << r.probes << ", \"collapses_detected\": " << r.collapses_detected
      << ", \"false_collapses\": " << r.false_collapses
      << ", \"alternatives_used\": " << r.alternatives_used
      << ", \"probe_around_failures\": " << r.probe_around_failures
      << ", \"return_safe\": " << r.return_safe << ", \"strides\": " << r.strides
      << ", \"records_dropped\": " << r.records_dropped
      << ", \"stop_reason\": " << (r.stop_reason.empty() ? "null" : JsonString(r.stop_reason))
      << ", \"probing_time_s\": " << JsonNumber(r.probing_time_s)
      << ", \"walking_time_s\": " << JsonNumber(r.walking_time_s)
      << ", \"probing_time_share\": " << JsonNumber(r.probing_time_share)
      << ", \"real_time_factor\": " << JsonNumber(r.real_time_factor)
      << ", \"wall_time_s\": " << JsonNumber(r.wall_time_s) << "}";
  }
  j << (s.runs.empty() ? "]\n" : "\n  ]\n");
  j << "}\n";
  return j.str();
}

std::string SummaryMarkdown(const SuiteSummary& s) {
  std::ostringstream md;
  md << "# Suite " << s.suite << "\n\n";
  md << s.scenarios.size() << " scenarios x " << s.variants.size() << " variants x " << s.seeds
     << " seeds (" << s.first_seed << ".." << s.first_seed + static_cast<std::uint64_t>(s.seeds) - 1
     << ") = " << s.matrix_runs << " runs";
  if (s.shard == "merged") {
    md << "; merged from " << s.merged_from.size() << " shards";
  } else if (s.shard != "1/1") {
    md << "; shard " << s.shard;
  }
  md << "; " << s.runs.size() << " recorded";
  if (s.missing_runs > 0) md << ", **" << s.missing_runs << " missing**";
  md << "; wall time " << Fixed(s.wall_time_s, 0) << " s.\n\n";
  const std::vector<std::string> columns = {
      "scenario", "variant", "runs", "success", "falls (causes)", "trapped legs (runs)",
      "trapped feet", "crossing time median / worst (s)", "distance median / min (m)",
      "probes per run", "collapses detected", "false collapses (rigid ground)",
      "alternatives used", "return-safe", "time probing (median)",
      "real-time factor median / min"};
  const auto header = [&md](const std::vector<std::string>& names) {
    md << "|";
    for (const std::string& name : names) md << " " << name << " |";
    md << "\n|";
    for (std::size_t i = 0; i < names.size(); ++i) md << "---|";
    md << "\n";
  };
  const auto dashes = [&md](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) md << " - |";
    md << "\n";
  };
  header(columns);
  for (const GroupSummary& g : s.groups) {
    md << "| " << g.scenario << " | " << g.variant << " | ";
    if (g.ran == 0) {
      const std::string why = UnavailableWhy(g.unavailable_message);
      md << g.runs << " | unavailable";
      if (!why.empty()) md << ": " << MarkdownCell(why);
      md << " |";
      dashes(columns.size() - 4);
      continue;
    }
    md << g.ran;
    std::vector<std::string> notes;
    if (g.unavailable > 0) notes.push_back(std::to_string(g.unavailable) + " unavailable");
    if (g.errors > 0) notes.push_back(std::to_string(g.errors) + " crashed");
    if (g.interrupted > 0) notes.push_back(std::to_string(g.interrupted) + " interrupted");
    for (std::size_t i = 0; i < notes.size(); ++i) md << (i ? ", " : " (") << notes[i];
    md << (notes.empty() ? "" : ")") << " | " << g.successes << "/" << g.ran << " ("
       << Fixed(100.0 * g.success_rate, 0) << " %) | " << g.falls;
    if (!g.fall_causes.empty()) {
      std::size_t k = 0;
      for (const auto& [cause, count] : g.fall_causes)
        md << (k++ ? ", " : " (") << cause << " " << count;
      md << ")";
    }
    md << " | " << g.trapped_legs << " (" << g.runs_with_trapped_legs << ") | " << g.trapped_feet
       << " | " << Fixed(g.crossing_time_median_s, 1) << " / " << Fixed(g.crossing_time_worst_s, 1)
       << " | " << Fixed(g.distance_median_m, 2) << " / " << Fixed(g.distance_min_m, 2) << " | ";
    if (g.runs_with_probing == 0) {
      md << "- | - | - | - | - | - | ";  // the baseline (or a walk without a probing record)
    } else {
      md << Fixed(g.probes_per_run_median, 1) << " | " << g.collapses_detected << " | "
         << g.false_collapses << " | " << g.alternatives_used << " | " << g.return_safe << " | "
         << Fixed(100.0 * g.probing_time_share_median, 0) << " % | ";
    }
    md << Fixed(g.real_time_factor_median, 1) << "x / " << Fixed(g.real_time_factor_min, 1)
       << "x |\n";
  }
  md << "\nSuccess: the goal reached (a fall ends a run first); the rate is over the runs that "
        "ran. Crossing time: from the walk's start to the goal, successes only. Trapped legs and "
        "feet: ground truth. Probing figures: from each run's metrics.json, for walks that probed "
        "(\"-\": none did, as for the MPC-only baseline); time probing: the share of the probing "
        "walk's time with a foot being pressed (PROBE, PROBE_AROUND).\n";

  // One row per run: what each seed did.
  md << "\n## Runs\n\n";
  const std::vector<std::string> run_columns = {
      "scenario", "variant", "seed", "outcome", "crossing time (s)", "distance (m)",
      "fall (cause, time s)", "trapped legs", "trapped feet", "probes", "collapses detected",
      "alternatives used", "return-safe", "time probing", "walk stopped", "real-time factor"};
  header(run_columns);
  for (const RunRecord& r : s.runs) {
    md << "| " << r.scenario << " | " << r.variant << " | " << r.seed << " | ";
    if (r.status != "ok") {
      const std::string why = r.status == "unavailable" ? UnavailableWhy(r.message) : r.message;
      md << r.status;
      if (!why.empty()) md << ": " << MarkdownCell(why);
      md << " |";
      dashes(run_columns.size() - 4);
      continue;
    }
    md << r.outcome << " | " << Fixed(r.crossing_time_s, 1) << " | " << Fixed(r.distance_m, 2)
       << " | ";
    if (r.falls > 0) {
      md << r.fall_cause << ", " << Fixed(r.fall_time_s, 1);
    } else {
      md << "-";
    }
    md << " | " << r.trapped_legs << " | " << r.trapped_feet << " | ";
    if (r.has_probing) {
      md << r.probes << " | " << r.collapses_detected << " | " << r.alternatives_used << " | "
         << r.return_safe << " | " << Fixed(100.0 * r.probing_time_share, 0) << " % | "
         << MarkdownCell(r.stop_reason.empty() ? "-" : r.stop_reason) << " | ";
    } else {
      md << "- | - | - | - | - | - | ";
    }
    md << Fixed(r.real_time_factor, 1) << "x |\n";
  }
  return md.str();
}

SuiteSummary ReadSummaryJson(const std::filesystem::path& path) {
  const YAML::Node n = ReadJsonFile(path);
  if (!n.IsMap()) throw std::runtime_error(path.string() + ": not a summary.json (no object)");
  SuiteSummary s;
  s.suite = Require(n, "suite", path);
  s.suite_file = StringOr(n["suite_file"]);
  s.scenarios = StringList(n["scenarios"]);
  s.scenario_files = StringList(n["scenario_files"]);
  s.variants = StringList(n["variants"]);
  s.first_seed = static_cast<std::uint64_t>(std::stod(Require(n, "first_seed", path)));
  s.seeds = std::stoi(Require(n, "seeds", path));
  s.matrix_runs = std::stoi(Require(n, "matrix_runs", path));
  s.shard = Require(n, "shard", path);
  s.merged_from = StringList(n["merged_from"]);
  s.missing_runs = IntOr(n["missing_runs"]);
  s.wall_time_s = NumberOr(n["wall_time_s"], 0.0);
  const YAML::Node runs = n["runs"];
  if (!Present(runs) || !runs.IsSequence()) {
    throw std::runtime_error(path.string() + ": runs: missing, not a summary.json of "
                             "surefoot-sim eval");
  }
  for (const YAML::Node& run : runs) s.runs.push_back(RecordFromJson(run));
  Summarize(&s);
  return s;
}

SuiteSummary MergeSummaries(const std::vector<std::filesystem::path>& dirs,
                            const std::filesystem::path& out_dir) {
  if (dirs.empty()) throw std::runtime_error("--merge needs at least one folder");
  SuiteSummary merged;
  std::set<std::tuple<std::string, std::string, std::uint64_t>> seen;
  for (const std::filesystem::path& dir : dirs) {
    if (!std::filesystem::exists(dir / "summary.json")) {
      throw std::runtime_error(dir.string() + ": no summary.json (not an eval output folder)");
    }
  }
  const std::filesystem::path out_abs = std::filesystem::absolute(out_dir).lexically_normal();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::filesystem::path file = dirs[i] / "summary.json";
    SuiteSummary part = ReadSummaryJson(file);
    if (i == 0) {
      merged = part;
      merged.runs.clear();
      merged.merged_from.clear();
      merged.wall_time_s = 0.0;
      merged.shard = "merged";
    } else if (part.suite != merged.suite || part.scenarios != merged.scenarios ||
               part.variants != merged.variants || part.seeds != merged.seeds ||
               part.first_seed != merged.first_seed) {
      throw std::runtime_error(dirs[i].string() + ": another suite (" + part.suite + ", " +
                               std::to_string(part.scenarios.size()) + " scenarios, " +
                               std::to_string(part.variants.size()) + " variants, " +
                               std::to_string(part.seeds) + " seeds) than " + dirs[0].string() +
                               " (" + merged.suite + ", " + std::to_string(merged.scenarios.size()) +
                               " scenarios, " + std::to_string(merged.variants.size()) +
                               " variants, " + std::to_string(merged.seeds) + " seeds)");
    }
    merged.merged_from.push_back(dirs[i].string());
    merged.wall_time_s += part.wall_time_s;
    const std::filesystem::path dir_abs = std::filesystem::absolute(dirs[i]).lexically_normal();
    for (RunRecord& r : part.runs) {
      if (!seen.insert({r.scenario, r.variant, r.seed}).second) {
        throw std::runtime_error(dirs[i].string() + ": run " + r.scenario + "/" + r.variant +
                                 "/seed-" + std::to_string(r.seed) +
                                 " is also in an earlier folder (shards overlap)");
      }
      const std::filesystem::path run_dir = std::filesystem::path(r.dir).is_absolute()
                                                ? std::filesystem::path(r.dir)
                                                : dir_abs / r.dir;
      r.dir = run_dir.lexically_normal().lexically_relative(out_abs).string();
      merged.runs.push_back(r);
    }
  }
  // Matrix order: scenario, variant, seed.
  const auto index_of = [](const std::vector<std::string>& list, const std::string& item) {
    return std::find(list.begin(), list.end(), item) - list.begin();
  };
  std::stable_sort(merged.runs.begin(), merged.runs.end(),
                   [&](const RunRecord& a, const RunRecord& b) {
                     return std::make_tuple(index_of(merged.scenarios, a.scenario),
                                            index_of(merged.variants, a.variant), a.seed) <
                            std::make_tuple(index_of(merged.scenarios, b.scenario),
                                            index_of(merged.variants, b.variant), b.seed);
                   });
  merged.missing_runs = merged.matrix_runs - static_cast<int>(merged.runs.size());
  Summarize(&merged);
  return merged;
}

}  // namespace surefoot::sim
