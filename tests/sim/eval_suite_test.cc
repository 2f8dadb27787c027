// Suites (sim/eval/suite.h): validation of the file and of its scenarios, the matrix and its
// shards; summaries (sim/eval/summary.h): a run's record from its files, the figures per scenario
// and variant, summary.json read back, and the merge of shards.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "config/yaml_reader.h"
#include "sim/eval/json.h"
#include "sim/eval/summary.h"
#include "sim/eval/suite.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"

namespace surefoot::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = SUREFOOT_SOURCE_DIR;
const fs::path kScenarios = kSource / "config" / "scenarios";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(SUREFOOT_BINARY_DIR) / "tests_output" / "eval_suite" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A suite over the shipped scenarios (folder config/scenarios), with `extra` appended.
constexpr const char* kGood =
    "name: test\n"
    "seeds: 3\n"
    "variants: [probe-blind, baseline]\n"
    "scenarios:\n"
    "  - file: planks.yaml\n"
    "    duration: 20\n"
    "  - file: flat.yaml\n"
    "    name: flat_control\n";

Suite Parse(const std::string& text) { return ParseSuite(text, "suite.yaml", kScenarios); }

// The message of the ConfigError that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const config::ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(EvalSuiteTest, ReadsScenariosVariantsAndSeeds) {
  const Suite suite = Parse(kGood);
  EXPECT_EQ(suite.name, "test");
  EXPECT_EQ(suite.seeds, 3);
  EXPECT_EQ(suite.first_seed, 1u);
  ASSERT_EQ(suite.variants.size(), 2u);
  EXPECT_EQ(suite.variants[0], WalkVariant::kProbeBlind);
  EXPECT_EQ(suite.variants[1], WalkVariant::kBaseline);
  ASSERT_EQ(suite.scenarios.size(), 2u);
  EXPECT_EQ(suite.scenarios[0].name, "planks");
  EXPECT_EQ(suite.scenarios[0].file, (kScenarios / "planks.yaml").lexically_normal());
  EXPECT_EQ(suite.scenarios[0].terrain, "planks");
  ASSERT_TRUE(suite.scenarios[0].duration_s.has_value());
  EXPECT_DOUBLE_EQ(*suite.scenarios[0].duration_s, 20.0);
  EXPECT_DOUBLE_EQ(suite.scenarios[0].walk_start_s, 3.0);
  EXPECT_DOUBLE_EQ(suite.scenarios[0].course_length_m, 2.6);
  EXPECT_EQ(suite.scenarios[1].name, "flat_control");
  EXPECT_FALSE(suite.scenarios[1].duration_s.has_value());
}

TEST(EvalSuiteTest, TakesAbsoluteScenarioPathsOutsideTheRepository) {
  const fs::path dir = TempDir("absolute");
  fs::copy_file(kScenarios / "planks.yaml", dir / "my_planks.yaml");
  const Suite suite = Parse("name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: " +
                            (dir / "my_planks.yaml").string() + "\n");
  ASSERT_EQ(suite.scenarios.size(), 1u);
  EXPECT_EQ(suite.scenarios[0].file, dir / "my_planks.yaml");
}

TEST(EvalSuiteTest, ShippedSuitesLoad) {
  for (const char* name : {"smoke.yaml", "paper.yaml", "figures.yaml", "planks_crossing.yaml"}) {
    SCOPED_TRACE(name);
    const Suite suite = LoadSuite(kSource / "config" / "suites" / name);
    EXPECT_FALSE(suite.scenarios.empty());
  }
  const Suite paper = LoadSuite(kSource / "config" / "suites" / "paper.yaml");
  EXPECT_EQ(paper.seeds, 10);
  EXPECT_EQ(paper.variants.size(), 3u);
  std::set<std::string> terrains;
  for (const SuiteScenario& s : paper.scenarios) terrains.insert(s.terrain);
  EXPECT_EQ(terrains, (std::set<std::string>{"planks", "rocks", "foam", "flat"}));
  // The full-length comparison: the plank field, ten seeds, the probing walk and the baseline.
  const Suite crossing = LoadSuite(kSource / "config" / "suites" / "planks_crossing.yaml");
  EXPECT_EQ(crossing.seeds, 10);
  EXPECT_EQ(crossing.variants,
            (std::vector<WalkVariant>{WalkVariant::kProbeBlind, WalkVariant::kBaseline}));
  ASSERT_EQ(crossing.scenarios.size(), 1u);
  EXPECT_EQ(crossing.scenarios[0].terrain, "planks");
}

TEST(EvalSuiteTest, RefusesUnknownKeysWithFileLineAndAllowedKeys) {
  const std::string error = ErrorOf(std::string(kGood) + "sedes: 4\n");
  EXPECT_NE(error.find("suite.yaml:9: sedes: unknown key"), std::string::npos) << error;
  EXPECT_NE(error.find("seeds"), std::string::npos) << error;  // the allowed keys are listed
  const std::string inner = ErrorOf(
      "name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: flat.yaml\n    durration: 3\n");
  EXPECT_NE(inner.find("suite.yaml:6: scenarios[0].durration: unknown key"), std::string::npos)
      << inner;
}

TEST(EvalSuiteTest, RefusesValuesOutOfRangeNamingValueAndRange) {
  std::string text = kGood;
  text.replace(text.find("seeds: 3"), 8, "seeds: 0");
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find("suite.yaml:2: seeds: out of range: got 0, allowed [1, 10000]"),
            std::string::npos)
      << error;
  text = kGood;
  text.replace(text.find("duration: 20"), 12, "duration: -1");
  const std::string duration = ErrorOf(text);
  EXPECT_NE(duration.find("scenarios[0].duration: out of range: got -1, allowed (0, 86400]"),
            std::string::npos)
      << duration;
  text = kGood;
  text.replace(text.find("duration: 20"), 12, "duration: 2");
  const std::string before_walk = ErrorOf(text);
  EXPECT_NE(before_walk.find("scenarios[0].duration: ends before the scenario's walk starts: got 2"),
            std::string::npos)
      << before_walk;
}

TEST(EvalSuiteTest, RefusesUnknownAndRepeatedVariants) {
  std::string text = kGood;
  text.replace(text.find("probe-blind"), 11, "probing");
  const std::string unknown = ErrorOf(text);
  EXPECT_NE(unknown.find("suite.yaml:3: variants[0]: not an allowed choice: got probing, allowed "
                         "one of {probe-blind, probe-map, baseline}"),
            std::string::npos)
      << unknown;
  text = kGood;
  text.replace(text.find("probe-blind"), 11, "baseline");
  const std::string twice = ErrorOf(text);
  EXPECT_NE(twice.find("variants[1]: listed twice: got baseline"), std::string::npos) << twice;
  text = kGood;
  text.replace(text.find("[probe-blind, baseline]"), 23, "[]");
  const std::string none = ErrorOf(text);
  EXPECT_NE(none.find("variants: wrong length"), std::string::npos) << none;
}

TEST(EvalSuiteTest, RefusesMissingScenarioFilesAndScenariosWithoutAWalk) {
  const std::string missing =
      ErrorOf("name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: nowhere.yaml\n");
  EXPECT_NE(missing.find("suite.yaml:5: scenarios[0].file: no such scenario file: got " +
                         (kScenarios / "nowhere.yaml").string()),
            std::string::npos)
      << missing;
  const std::string no_walk = ErrorOf(
      "name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: three_leg_stance.yaml\n");
  EXPECT_NE(no_walk.find("scenarios[0].file: the scenario has no walk: nothing to cross"),
            std::string::npos)
      << no_walk;
}

TEST(EvalSuiteTest, RefusesABadScenarioWithTheScenarioFilesLine) {
  const fs::path dir = TempDir("bad_scenario");
  std::string text = ReadFile(kScenarios / "planks.yaml");
  text.replace(text.find("rows: 4"), 7, "rows: 0");
  std::ofstream(dir / "bad.yaml") << text;
  const std::string error = ErrorOf("name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: " +
                                    (dir / "bad.yaml").string() + "\n");
  EXPECT_NE(error.find("bad.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find("terrain.rows: out of range: got 0"), std::string::npos) << error;
}

TEST(EvalSuiteTest, RefusesRepeatedScenarioNamesAndNamesUnfitForFolders) {
  const std::string twice = ErrorOf(
      "name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: flat.yaml\n  - file: "
      "flat.yaml\n");
  EXPECT_NE(twice.find("scenarios[1].file: a second scenario of this name: got flat"),
            std::string::npos)
      << twice;
  const std::string slash = ErrorOf(
      "name: t\nseeds: 1\nvariants: [baseline]\nscenarios:\n  - file: flat.yaml\n    name: a/b\n");
  EXPECT_NE(slash.find("scenarios[0].name: not usable as a folder name: got a/b"),
            std::string::npos)
      << slash;
}

TEST(EvalSuiteTest, MatrixIsInSuiteOrderAndShardsPartitionIt) {
  const Suite suite = Parse(kGood);
  const std::vector<SuiteRun> matrix = MatrixOf(suite);
  ASSERT_EQ(matrix.size(), 12u);  // 2 scenarios x 2 variants x 3 seeds
  EXPECT_EQ(matrix[0].dir, fs::path("runs/planks/probe-blind/seed-1"));
  EXPECT_EQ(matrix[4].dir, fs::path("runs/planks/baseline/seed-2"));
  EXPECT_EQ(matrix[11].dir, fs::path("runs/flat_control/baseline/seed-3"));
  for (int count : {1, 2, 5, 12, 13}) {
    std::multiset<int> seen;
    for (int k = 1; k <= count; ++k) {
      const std::vector<SuiteRun> part = ShardOf(matrix, Shard{k, count});
      EXPECT_EQ(part.size(), ShardOf(matrix, Shard{k, count}).size());  // the same every time
      for (const SuiteRun& run : part) {
        EXPECT_EQ(run.position % count, k - 1);
        seen.insert(run.position);
      }
    }
    EXPECT_EQ(seen.size(), matrix.size()) << count << " shards";
    EXPECT_EQ(std::set<int>(seen.begin(), seen.end()).size(), matrix.size()) << count;
  }
}

TEST(EvalSuiteTest, ParsesShardsAndRefusesBadOnes) {
  const Shard shard = ParseShard("3/7");
  EXPECT_EQ(shard.index, 3);
  EXPECT_EQ(shard.count, 7);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2/3", "-1/2", ""}) {
    SCOPED_TRACE(bad);
    try {
      ParseShard(bad);
      FAIL() << "accepted";
    } catch (const UsageError& error) {
      EXPECT_NE(std::string(error.what()).find("not K/N with 1 <= K <= N"), std::string::npos);
    }
  }
}

// ---- summaries ----

// ---- run --variant, --no-probe and the scenario's walk.probe ----

TEST(EvalVariantTest, TheVariantOrElseTheScenarioAndNoProbeDecideTheWalk) {
  Scenario probing;
  probing.walk = ScenarioWalk{};  // walk.probe: true, its default
  Scenario not_probing;
  not_probing.walk = ScenarioWalk{};
  not_probing.walk->probe = false;
  const Scenario no_walk;
  const auto resolve = [](const std::vector<std::string>& args, const Scenario& scenario) {
    return ResolveWalkVariant(ParseRunArguments(args), scenario);
  };
  // No --variant: the scenario's own choice, --no-probe making it the baseline.
  EXPECT_FALSE(ParseRunArguments({"s.yaml"}).variant.has_value());
  EXPECT_EQ(resolve({"s.yaml"}, probing), WalkVariant::kProbeBlind);
  EXPECT_EQ(resolve({"s.yaml"}, not_probing), WalkVariant::kBaseline);
  EXPECT_EQ(resolve({"s.yaml", "--no-probe"}, probing), WalkVariant::kBaseline);
  EXPECT_EQ(resolve({"s.yaml"}, no_walk), WalkVariant::kBaseline);
  // --variant: whatever the scenario says.
  EXPECT_EQ(resolve({"s.yaml", "--variant", "baseline"}, probing), WalkVariant::kBaseline);
  EXPECT_EQ(resolve({"s.yaml", "--variant", "probe-blind"}, not_probing),
            WalkVariant::kProbeBlind);
  EXPECT_EQ(resolve({"s.yaml", "--variant=probe-map"}, probing), WalkVariant::kProbeMap);
  // --no-probe agrees with the baseline only.
  EXPECT_EQ(resolve({"s.yaml", "--no-probe", "--variant", "baseline"}, probing),
            WalkVariant::kBaseline);
  for (const char* variant : {"probe-blind", "probe-map"}) {
    SCOPED_TRACE(variant);
    try {
      ParseRunArguments({"s.yaml", "--variant", variant, "--no-probe"});
      ADD_FAILURE() << "--no-probe with --variant " << variant << " was taken";
    } catch (const UsageError& error) {
      EXPECT_EQ(std::string(error.what()), std::string("--no-probe and --variant ") + variant +
                                               " contradict each other: --no-probe is the "
                                               "baseline (--variant baseline)");
    }
  }
  EXPECT_THROW(ParseRunArguments({"s.yaml", "--variant", "probing"}), UsageError);
  EXPECT_THROW(ParseRunArguments({"s.yaml", "--variant"}), UsageError);
  EXPECT_THROW(ParseRunArguments({"s.yaml", "--controller", "wbc", "--variant", "probe-blind"}),
               UsageError);
}

class EvalSummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    suite_ = Parse(kGood);
  }

  // Writes the files of a run of the matrix at `position` and returns its record.
  RunRecord Record(int position, const std::string& metrics, int exit_code = 0,
                   const std::string& terrain = "", const std::string& stderr_text = "") {
    const SuiteRun run = MatrixOf(suite_)[static_cast<std::size_t>(position)];
    const fs::path dir = dir_ / run.dir;
    fs::create_directories(dir);
    if (!metrics.empty()) WriteTextFile(dir / "metrics.json", metrics);
    if (!terrain.empty()) WriteTextFile(dir / "terrain.json", terrain);
    WriteTextFile(dir / "stderr.txt", stderr_text);
    RunExit exit;
    exit.exit_code = exit_code;
    exit.wall_time_s = 2.0;
    return ReadRunRecord(suite_, run, dir_, exit);
  }

  fs::path dir_;
  Suite suite_;
};

constexpr const char* kTerrain = R"({"scenario": "planks", "seed": 1,
  "boxes": [{"kind": "static", "centre": [0.5, 0, 0.06], "size": [1, 0.8, 0.12],
             "R_WG": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
            {"kind": "plank", "centre": [1.1, -0.1, 0.111], "size": [0.25, 0.2, 0.018],
             "R_WG": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
            {"kind": "static", "centre": [1.1, 0, 0.05], "size": [1, 0.1, 0.1],
             "R_WG": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}],
  "spheres": []})";

std::string ProbingMetrics(const std::string& outcome, double time_s) {
  return R"({"scenario": "planks", "seed": 1, "outcome": ")" + outcome + R"(", "time_s": )" +
         std::to_string(time_s) + R"(, "distance_m": 2.3, "falls": 0, "fall_time_s": null,
    "fall_reason": null, "feet_trapped": 0, "trapped_feet": [], "real_time_factor": 4.5,
    "probing": {"walk": "probing", "probes": 3, "collapses_detected": 2, "alternatives_used": 1,
      "probe_around_failures": 1, "return_safe": 1, "strides": 2,
      "stop_reason": "every alternative foothold failed", "probing_time_s": 20,
      "walking_time_s": 80, "probing_time_share": 0.25, "records_dropped": 0,
      "stride_to": {"solves": 3}, "log": [
      {"t_s": 5, "leg": 0, "attempt": 0, "point": "centre", "p_WF": [0.7, 0.1, 0.12],
       "verdict": "collapsed"},
      {"t_s": 6, "leg": 0, "attempt": 1, "point": "centre", "p_WF": [1.1, -0.15, 0.12],
       "verdict": "collapsed"},
      {"t_s": 7, "leg": 0, "attempt": 2, "point": "centre", "p_WF": [1.2, -0.15, 0.12],
       "verdict": "safe"}]}})";
}

TEST_F(EvalSummaryTest, ReadsAProbingRunAndCountsCollapsesOnRigidGroundAsFalse) {
  const RunRecord r = Record(0, ProbingMetrics("goal_reached", 103.5), 0, kTerrain);
  EXPECT_EQ(r.status, "ok");
  EXPECT_TRUE(r.success);
  EXPECT_DOUBLE_EQ(r.crossing_time_s, 100.5);  // less the walk's start, 3 s
  EXPECT_DOUBLE_EQ(r.distance_m, 2.3);
  EXPECT_TRUE(r.has_probing);
  EXPECT_EQ(r.probes, 3);
  EXPECT_EQ(r.collapses_detected, 2);
  EXPECT_EQ(r.return_safe, 1);
  EXPECT_EQ(r.alternatives_used, 1);
  EXPECT_EQ(r.probe_around_failures, 1);
  EXPECT_EQ(r.strides, 2);
  EXPECT_EQ(r.stop_reason, "every alternative foothold failed");
  EXPECT_DOUBLE_EQ(r.probing_time_s, 20.0);
  EXPECT_DOUBLE_EQ(r.probing_time_share, 0.25);
  // The first collapse is on the static deck, the second on the plank (above the beam).
  EXPECT_EQ(r.false_collapses, 1);
  EXPECT_DOUBLE_EQ(r.real_time_factor, 4.5);
}

TEST_F(EvalSummaryTest, ABaselinesProbingRecordIsNotAProbingWalk) {
  // The daemon controller writes a "probing" record for every walk; the baseline's says so.
  const RunRecord r = Record(1, R"({"outcome": "time_out", "time_s": 30, "distance_m": 1.0,
      "falls": 0, "legs_trapped": 0, "trapped_legs": [], "feet_trapped": 1,
      "trapped_feet": [{"leg": "RR", "time_s": 20}],
      "probing": {"walk": "baseline", "probes": 0, "collapses_detected": 0,
        "alternatives_used": 0, "return_safe": 0, "strides": 0, "stop_reason": "none",
        "probing_time_s": 0, "walking_time_s": 0, "probing_time_share": 0, "log": []}})");
  EXPECT_EQ(r.status, "ok");
  EXPECT_FALSE(r.has_probing);
  EXPECT_EQ(r.probe_walk, "baseline");
  EXPECT_TRUE(r.stop_reason.empty());
  EXPECT_TRUE(std::isnan(r.probing_time_share));
  EXPECT_EQ(r.trapped_legs, 0);  // the leg record is there and empty
  EXPECT_EQ(r.trapped_feet, 1);
  // A share missing from the record is the probing time over the walking time.
  const RunRecord derived = Record(2, R"({"outcome": "time_out", "time_s": 30,
      "probing": {"walk": "probing", "probes": 1, "probing_time_s": 3, "walking_time_s": 12}})");
  EXPECT_TRUE(derived.has_probing);
  EXPECT_DOUBLE_EQ(derived.probing_time_share, 0.25);
}

TEST_F(EvalSummaryTest, ReadsABaselineFallAndTrappedLegsWhateverTheirSpelling) {
  const RunRecord r = Record(1, R"({"outcome": "fell", "time_s": 40.5, "distance_m": 0.8,
      "falls": 1, "fall_time_s": 40.5, "fall_reason": "tilt", "feet_trapped": 2,
      "trapped_feet": [{"leg": "FR", "time_s": 30}, {"leg": "RL", "time_s": 35}],
      "real_time_factor": 3})");
  EXPECT_EQ(r.status, "ok");
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(std::isnan(r.crossing_time_s));
  EXPECT_EQ(r.falls, 1);
  EXPECT_EQ(r.fall_cause, "tilt");
  EXPECT_EQ(r.trapped_legs, 2);
  EXPECT_FALSE(r.has_probing);
  const RunRecord later = Record(2, R"({"outcome": "fell", "time_s": 12, "falls": 1,
      "fall_list": [{"time_s": 11.5, "cause": "thigh_on_terrain"}],
      "trapped_legs": [{"leg": "FL", "time_s": 10}]})");
  EXPECT_EQ(later.fall_cause, "thigh_on_terrain");
  EXPECT_DOUBLE_EQ(later.fall_time_s, 11.5);
  EXPECT_EQ(later.trapped_legs, 1);
  EXPECT_TRUE(std::isnan(later.distance_m));  // absent, not zero
}

TEST_F(EvalSummaryTest, RecordsUnavailableVariantsAndCrashesFromTheExitStatus) {
  const RunRecord unavailable =
      Record(0, "", 3, "", "surefoot-sim run: unavailable: --variant probe-blind needs ...\n");
  EXPECT_EQ(unavailable.status, "unavailable");
  EXPECT_EQ(unavailable.message, "surefoot-sim run: unavailable: --variant probe-blind needs ...");
  const RunRecord crashed = Record(1, "", 1, "", "[planks seed 2] t 5/20 s\nsurefoot-sim: boom\n");
  EXPECT_EQ(crashed.status, "error");
  EXPECT_EQ(crashed.message, "exit code 1: surefoot-sim: boom");
  const RunRecord no_metrics = Record(2, "", 0);
  EXPECT_EQ(no_metrics.status, "error");
  EXPECT_NE(no_metrics.message.find("metrics.json: cannot read"), std::string::npos)
      << no_metrics.message;
  const RunRecord garbled = Record(4, "{\"outcome\": [", 0);
  EXPECT_EQ(garbled.status, "error");
  EXPECT_NE(garbled.message.find("not valid JSON"), std::string::npos) << garbled.message;
}

TEST_F(EvalSummaryTest, SummarisesPerScenarioAndVariant) {
  SuiteSummary summary = SummaryOf(suite_, Shard{});
  // planks/probe-blind: unavailable x3; planks/baseline: two successes and a fall.
  for (int p = 0; p < 3; ++p) summary.runs.push_back(Record(p, "", 3, "", "unavailable: x\n"));
  summary.runs.push_back(Record(3, ProbingMetrics("goal_reached", 53.0), 0, kTerrain));
  summary.runs.push_back(Record(4, ProbingMetrics("goal_reached", 73.0), 0, kTerrain));
  summary.runs.push_back(Record(5, R"({"outcome": "fell", "time_s": 20, "distance_m": 0.5,
      "falls": 1, "fall_reason": "height", "trapped_feet": [{"leg": "FR", "time_s": 19}],
      "real_time_factor": 2})"));
  Summarize(&summary);
  ASSERT_EQ(summary.groups.size(), 4u);
  const GroupSummary& blind = summary.groups[0];
  EXPECT_EQ(blind.runs, 3);
  EXPECT_EQ(blind.ran, 0);
  EXPECT_EQ(blind.unavailable, 3);
  EXPECT_TRUE(std::isnan(blind.success_rate));
  const GroupSummary& base = summary.groups[1];
  EXPECT_EQ(base.variant, "baseline");
  EXPECT_EQ(base.ran, 3);
  EXPECT_EQ(base.successes, 2);
  EXPECT_DOUBLE_EQ(base.success_rate, 2.0 / 3.0);
  EXPECT_EQ(base.falls, 1);
  EXPECT_EQ(base.fall_causes.at("height"), 1);
  EXPECT_EQ(base.trapped_legs, 1);
  EXPECT_EQ(base.runs_with_trapped_legs, 1);
  EXPECT_DOUBLE_EQ(base.crossing_time_median_s, 60.0);  // (50 + 70) / 2
  EXPECT_DOUBLE_EQ(base.crossing_time_worst_s, 70.0);
  EXPECT_DOUBLE_EQ(base.distance_median_m, 2.3);
  EXPECT_DOUBLE_EQ(base.distance_min_m, 0.5);
  EXPECT_EQ(base.runs_with_probing, 2);
  EXPECT_EQ(base.probes, 6);
  EXPECT_EQ(base.false_collapses, 2);
  EXPECT_DOUBLE_EQ(base.real_time_factor_median, 4.5);
  EXPECT_EQ(summary.groups[2].runs, 0);  // flat_control has no records
  const std::string md = SummaryMarkdown(summary);
  EXPECT_NE(md.find("| planks | probe-blind | 3 | unavailable: x |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| planks | baseline | 3 | 2/3 (67 %) | 1 (height 1) | 1 (1) | 1 | 60.0 / 70.0 "
                    "| 2.30 / 0.50 | 3.0 | 4 | 2 | 2 | 2 | 25 % | 4.5x / 2.0x |"),
            std::string::npos)
      << md;
  EXPECT_EQ(base.alternatives_used, 2);
  EXPECT_EQ(base.probe_around_failures, 2);
  EXPECT_DOUBLE_EQ(base.probing_time_share_median, 0.25);
  EXPECT_EQ(base.stop_reasons.at("every alternative foothold failed"), 2);
  // The runs' own rows: an unavailable one, a probing success and the baseline's fall.
  EXPECT_NE(md.find("| planks | probe-blind | 1 | unavailable: x | - |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| planks | baseline | 1 | goal_reached | 50.0 | 2.30 | - | 0 | 0 | 3 | 2 | 1 "
                    "| 1 | 25 % | every alternative foothold failed | 4.5x |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| planks | baseline | 3 | fell | - | 0.50 | height, - | 1 | 1 | - |"),
            std::string::npos)
      << md;
}

TEST_F(EvalSummaryTest, SummaryJsonReadsBackToTheSameFigures) {
  SuiteSummary summary = SummaryOf(suite_, Shard{2, 3});
  summary.runs.push_back(Record(3, ProbingMetrics("goal_reached", 53.123456789), 0, kTerrain));
  summary.runs.push_back(Record(5, R"({"outcome": "fell", "time_s": 20.1, "falls": 1,
      "fall_reason": "tilt", "real_time_factor": 2.25})"));
  summary.runs.push_back(Record(6, "", 3, "", "unavailable: y\n"));
  Summarize(&summary);
  summary.wall_time_s = 12.5;
  const fs::path file = dir_ / "summary.json";
  WriteTextFile(file, SummaryJson(summary));
  const SuiteSummary back = ReadSummaryJson(file);
  EXPECT_EQ(SummaryJson(back), SummaryJson(summary));
  EXPECT_EQ(back.shard, "2/3");
}

TEST_F(EvalSummaryTest, MergeJoinsShardsAndRefusesOverlapsAndOtherSuites) {
  SuiteSummary whole = SummaryOf(suite_, Shard{});
  SuiteSummary one = SummaryOf(suite_, Shard{1, 2});
  SuiteSummary two = SummaryOf(suite_, Shard{2, 2});
  for (int p = 0; p < 12; ++p) {
    const std::string metrics = R"({"outcome": "goal_reached", "time_s": )" +
                                std::to_string(40 + p) + R"(, "distance_m": 2.3, "falls": 0})";
    const RunRecord r = Record(p, metrics);
    whole.runs.push_back(r);
    (p % 2 == 0 ? one : two).runs.push_back(r);
  }
  Summarize(&whole);
  Summarize(&one);
  Summarize(&two);
  fs::create_directories(dir_ / "a");
  fs::create_directories(dir_ / "b");
  WriteTextFile(dir_ / "a" / "summary.json", SummaryJson(one));
  WriteTextFile(dir_ / "b" / "summary.json", SummaryJson(two));
  const SuiteSummary merged = MergeSummaries({dir_ / "b", dir_ / "a"}, dir_ / "m");
  EXPECT_EQ(merged.shard, "merged");
  EXPECT_EQ(merged.missing_runs, 0);
  ASSERT_EQ(merged.runs.size(), 12u);
  EXPECT_EQ(merged.runs[0].dir, "../a/runs/planks/probe-blind/seed-1");
  ASSERT_EQ(merged.groups.size(), whole.groups.size());
  for (std::size_t i = 0; i < whole.groups.size(); ++i) {
    EXPECT_EQ(merged.groups[i].successes, whole.groups[i].successes);
    EXPECT_EQ(merged.groups[i].crossing_time_median_s, whole.groups[i].crossing_time_median_s);
  }
  // A shard given twice overlaps; a summary of another suite does not join.
  try {
    MergeSummaries({dir_ / "a", dir_ / "a"}, dir_ / "m");
    FAIL() << "merged a shard with itself";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("is also in an earlier folder (shards overlap)"),
              std::string::npos)
        << error.what();
  }
  SuiteSummary other = two;
  other.seeds = 4;
  fs::create_directories(dir_ / "c");
  WriteTextFile(dir_ / "c" / "summary.json", SummaryJson(other));
  try {
    MergeSummaries({dir_ / "a", dir_ / "c"}, dir_ / "m");
    FAIL() << "merged another suite";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("another suite"), std::string::npos) << error.what();
  }
  // One shard alone: the rest of the matrix is missing, and said so.
  EXPECT_EQ(MergeSummaries({dir_ / "a"}, dir_ / "m").missing_runs, 6);
}

}  // namespace
}  // namespace surefoot::sim
