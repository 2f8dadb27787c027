// `surefoot-sim eval` end to end, the real program running real (short) runs as its child
// processes: the smoke suite's summary and run folders, shards merged into the whole summary,
// the matrix of --list, a run that crashes and an interrupted suite, and bad arguments.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <set>
#include <thread>
#include <vector>

#include "sim/eval/json.h"
#include "sim/eval/summary.h"
#include "tests/sim/eval_test_util.h"

namespace surefoot::sim {
namespace {

using testing::ChildProcess;
using testing::ChildResult;
using testing::EvalTempDir;
using testing::PngSize;
using testing::ReadText;
using testing::RunSim;
namespace fs = std::filesystem;

const GroupSummary* Group(const SuiteSummary& s, const std::string& scenario,
                          const std::string& variant) {
  for (const GroupSummary& g : s.groups) {
    if (g.scenario == scenario && g.variant == variant) return &g;
  }
  return nullptr;
}

// The figures that do not depend on the machine's speed (the real-time factors and wall times
// do) must be the same, run by run and group by group.
void ExpectSameResults(const SuiteSummary& a, const SuiteSummary& b) {
  const auto same = [](double u, double v) { return (std::isnan(u) && std::isnan(v)) || u == v; };
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    SCOPED_TRACE(a.runs[i].dir);
    EXPECT_EQ(a.runs[i].scenario, b.runs[i].scenario);
    EXPECT_EQ(a.runs[i].variant, b.runs[i].variant);
    EXPECT_EQ(a.runs[i].seed, b.runs[i].seed);
    EXPECT_EQ(a.runs[i].status, b.runs[i].status);
    EXPECT_EQ(a.runs[i].outcome, b.runs[i].outcome);
    EXPECT_TRUE(same(a.runs[i].time_s, b.runs[i].time_s));
    EXPECT_TRUE(same(a.runs[i].distance_m, b.runs[i].distance_m));  // runs are deterministic
    EXPECT_EQ(a.runs[i].falls, b.runs[i].falls);
  }
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (std::size_t i = 0; i < a.groups.size(); ++i) {
    const GroupSummary& x = a.groups[i];
    const GroupSummary& y = b.groups[i];
    SCOPED_TRACE(x.scenario + "/" + x.variant);
    EXPECT_EQ(x.runs, y.runs);
    EXPECT_EQ(x.ran, y.ran);
    EXPECT_EQ(x.unavailable, y.unavailable);
    EXPECT_EQ(x.errors, y.errors);
    EXPECT_EQ(x.successes, y.successes);
    EXPECT_EQ(x.falls, y.falls);
    EXPECT_EQ(x.fall_causes, y.fall_causes);
    EXPECT_EQ(x.trapped_legs, y.trapped_legs);
    EXPECT_TRUE(same(x.crossing_time_median_s, y.crossing_time_median_s));
    EXPECT_TRUE(same(x.distance_median_m, y.distance_median_m));
    EXPECT_TRUE(same(x.distance_min_m, y.distance_min_m));
    EXPECT_EQ(x.probes, y.probes);
    EXPECT_EQ(x.collapses_detected, y.collapses_detected);
  }
}

TEST(EvalCommandTest, SmokeSuiteSummarisesEveryRunAndShardsMergeToTheSameSummary) {
  const fs::path dir = EvalTempDir("smoke");
  const auto start = std::chrono::steady_clock::now();
  const ChildResult eval = RunSim({"eval", "config/suites/smoke.yaml", "--jobs", "2",
                                   "--plot-runs", "--out", (dir / "whole").string()});
  std::printf("smoke suite: %.1f s wall\n%s",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              eval.out.c_str());
  // 4: the summary is written but matplotlib is missing (the plot tests say so).
  ASSERT_TRUE(eval.exit_code == 0 || eval.exit_code == 4) << eval.exit_code << "\n" << eval.err;
  EXPECT_NE(eval.err.find("surefoot-sim eval: smoke: 12 runs, 2 at a time"), std::string::npos)
      << eval.err;
  EXPECT_NE(eval.err.find("[12/12] "), std::string::npos) << eval.err;  // plain progress lines

  const SuiteSummary whole = ReadSummaryJson(dir / "whole" / "summary.json");
  EXPECT_EQ(whole.suite, "smoke");
  EXPECT_EQ(whole.matrix_runs, 12);  // 2 scenarios x 3 variants x 2 seeds
  ASSERT_EQ(whole.runs.size(), 12u);
  EXPECT_EQ(whole.missing_runs, 0);
  ASSERT_EQ(whole.groups.size(), 6u);
  for (const std::string scenario : {"planks", "flat"}) {
    const GroupSummary* map = Group(whole, scenario, "probe-map");
    ASSERT_NE(map, nullptr) << scenario;
    // The probing walk on the elevation map (the VFA on the planner thread) runs as the others.
    EXPECT_EQ(map->runs, 2);
    EXPECT_EQ(map->ran, 2);
    EXPECT_EQ(map->unavailable, 0);
    EXPECT_EQ(map->errors, 0);
    EXPECT_EQ(map->runs_with_probing, 2);
    const GroupSummary* blind = Group(whole, scenario, "probe-blind");
    ASSERT_NE(blind, nullptr) << scenario;
    EXPECT_EQ(blind->ran, 2);
    EXPECT_EQ(blind->errors, 0);
    EXPECT_EQ(blind->runs_with_probing, 2);  // the probing walk's record says it probed
    const GroupSummary* base = Group(whole, scenario, "baseline");
    ASSERT_NE(base, nullptr);
    EXPECT_EQ(base->ran, 2);
    EXPECT_EQ(base->errors, 0);
    EXPECT_EQ(base->runs_with_probing, 0);  // the MPC-only crawl's record says "baseline"
    EXPECT_EQ(base->probes, 0);
    EXPECT_GT(base->real_time_factor_median, 0.0);
  }
  for (const RunRecord& r : whole.runs) {
    SCOPED_TRACE(r.dir);
    const fs::path run_dir = dir / "whole" / r.dir;
    EXPECT_TRUE(fs::is_regular_file(run_dir / "stdout.txt"));
    EXPECT_TRUE(fs::is_regular_file(run_dir / "stderr.txt"));
    EXPECT_EQ(r.status, "ok") << r.message;
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_FALSE(r.outcome.empty());
    EXPECT_EQ(r.success, r.outcome == "goal_reached");
    EXPECT_LE(r.time_s, 15.0 + 1e-9);  // the smoke suite's duration
    EXPECT_TRUE(std::isfinite(r.distance_m));
    EXPECT_GT(r.real_time_factor, 0.0);
    const std::string metrics = ReadText(run_dir / "metrics.json");
    EXPECT_NE(metrics.find("\"variant\": \"" + r.variant + "\""), std::string::npos);
    EXPECT_EQ(r.has_probing, r.variant != "baseline");
    EXPECT_NE(metrics.find("\"seed\": " + std::to_string(r.seed)), std::string::npos);
    EXPECT_GT(ReadText(run_dir / "telemetry.csv").size(), 1000u);
    const YAML::Node terrain = ReadJsonFile(run_dir / "terrain.json");
    int planks = 0;
    for (const YAML::Node& box : terrain["boxes"]) planks += box["kind"].as<std::string>() == "plank";
    EXPECT_EQ(planks, r.scenario == "planks" ? 8 : 0);  // 4 rows of 2 on the plank field
  }
  const std::string md = ReadText(dir / "whole" / "summary.md");
  EXPECT_NE(md.find("# Suite smoke"), std::string::npos) << md;
  EXPECT_NE(md.find("| scenario | variant | runs | success | falls (causes) |"), std::string::npos);
  EXPECT_NE(md.find("| planks | baseline | 2 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| flat | baseline | 2 | "), std::string::npos) << md;
  EXPECT_EQ(eval.out.find("# Suite smoke"), 0u) << eval.out;  // the table on stdout too
  if (eval.exit_code == 0) {
    EXPECT_GT(PngSize(dir / "whole" / "plots" / "suite.png").first, 300u);
    for (const RunRecord& r : whole.runs) {  // --plot-runs: each run that ran is drawn
      EXPECT_EQ(PngSize(dir / "whole" / r.dir / "plots" / "path.png").first > 0,
                r.status != "unavailable")
          << r.dir;
    }
  }

  // The two halves of the matrix, merged, give the same results as the whole.
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string name = std::string("shard") + shard[0];
    const ChildResult part = RunSim({"eval", "config/suites/smoke.yaml", "--no-plots", "--shard",
                                     shard, "--out", (dir / name).string()});
    ASSERT_EQ(part.exit_code, 0) << part.err;
    EXPECT_NE(part.err.find("6 runs (shard " + std::string(shard) + " of 12)"), std::string::npos)
        << part.err;
    EXPECT_EQ(ReadSummaryJson(dir / name / "summary.json").runs.size(), 6u);
  }
  const ChildResult merge = RunSim({"eval", "--merge", (dir / "shard2").string(),
                                    (dir / "shard1").string(), "--no-plots", "--out",
                                    (dir / "merged").string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const SuiteSummary merged = ReadSummaryJson(dir / "merged" / "summary.json");
  EXPECT_EQ(merged.shard, "merged");
  EXPECT_EQ(merged.missing_runs, 0);
  ExpectSameResults(whole, merged);
  for (const RunRecord& r : merged.runs) {
    EXPECT_TRUE(fs::is_regular_file(dir / "merged" / r.dir / "stderr.txt")) << r.dir;
  }
}

TEST(EvalCommandTest, ListPrintsEachShardsPartOfTheMatrixTheSameEveryTime) {
  const ChildResult all = RunSim({"eval", "config/suites/paper.yaml", "--list", "--out", "O"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const std::vector<std::string> matrix = lines(all.out);
  ASSERT_EQ(matrix.size(), 150u);  // 5 scenarios x 3 variants x 10 seeds
  EXPECT_EQ(matrix[0].rfind("0 planks probe-blind 1 O/runs/planks/probe-blind/seed-1", 0), 0u)
      << matrix[0];
  std::multiset<std::string> joined;
  for (int k = 1; k <= 4; ++k) {
    const std::vector<std::string> args{"eval",  "config/suites/paper.yaml", "--list", "--out", "O",
                                        "--shard", std::to_string(k) + "/4"};
    const ChildResult part = RunSim(args);
    ASSERT_EQ(part.exit_code, 0) << part.err;
    EXPECT_EQ(part.out, RunSim(args).out);
    for (const std::string& line : lines(part.out)) joined.insert(line);
  }
  EXPECT_EQ(joined, std::multiset<std::string>(matrix.begin(), matrix.end()));
  const ChildResult wider = RunSim({"eval", "config/suites/paper.yaml", "--list", "--seeds", "12"});
  EXPECT_EQ(lines(wider.out).size(), 180u);
}

// The pids of the children of `parent` (from /proc).
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = ReadText(entry.path() / "stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

TEST(EvalCommandTest, ACrashedRunIsThatRunsFailureAndAStoppedSuiteSummarisesWhatFinished) {
  const fs::path dir = EvalTempDir("crash");
  WriteTextFile(dir / "long.yaml",
                "name: long\nseeds: 2\nvariants: [baseline]\nscenarios:\n  - file: " +
                    (testing::kSource / "config" / "scenarios" / "flat.yaml").string() +
                    "\n    duration: 600\n");
  ChildProcess eval({SUREFOOT_SIM, "eval", (dir / "long.yaml").string(), "--jobs", "2",
                     "--no-plots", "--out", (dir / "out").string()});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::vector<pid_t> children;
  while (children.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    children = ChildrenOf(eval.pid());
  }
  ASSERT_EQ(children.size(), 2u) << "the eval did not start both runs";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(::kill(children[0], SIGKILL), 0);  // a run that crashes
  while (eval.Peek().err.find("killed by SIGKILL") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_NE(eval.Peek().err.find("killed by SIGKILL"), std::string::npos) << eval.Peek().err;
  eval.Signal(SIGTERM);  // the operator stops the suite
  const ChildResult stopped = eval.Wait(std::chrono::seconds(60));
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;

  const SuiteSummary summary = ReadSummaryJson(dir / "out" / "summary.json");
  ASSERT_EQ(summary.runs.size(), 2u);
  int errors = 0;
  int interrupted = 0;
  for (const RunRecord& r : summary.runs) {
    if (r.status == "error") {
      ++errors;
      EXPECT_EQ(r.signal, SIGKILL);
      EXPECT_EQ(r.message.rfind("killed by SIGKILL", 0), 0u) << r.message;
      EXPECT_FALSE(r.success);
    } else {
      EXPECT_EQ(r.status, "interrupted") << r.message;
      EXPECT_EQ(r.outcome, "interrupted");  // it wrote what it had recorded
      ++interrupted;
    }
  }
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(interrupted, 1);
  const GroupSummary& g = summary.groups.at(0);
  EXPECT_EQ(g.ran, 2);
  EXPECT_EQ(g.errors, 1);
  EXPECT_EQ(g.successes, 0);
  EXPECT_NE(ReadText(dir / "out" / "summary.md").find("1 crashed, 1 interrupted"), std::string::npos);
}

// A suite stopped while runs are still waiting to start: they stay unstarted, the running one
// writes what it has, and the suite ends at once with a summary that counts the rest as missing
// (before 413e311 the loop waited for runs it would never start: this hung).
TEST(EvalCommandTest, AStoppedSuiteLeavesItsUnstartedRunsMissingAndEnds) {
  const fs::path dir = EvalTempDir("unstarted");
  WriteTextFile(dir / "long.yaml",
                "name: long\nseeds: 3\nvariants: [baseline]\nscenarios:\n  - file: " +
                    (testing::kSource / "config" / "scenarios" / "flat.yaml").string() +
                    "\n    duration: 600\n");
  ChildProcess eval({SUREFOOT_SIM, "eval", (dir / "long.yaml").string(), "--jobs", "1",
                     "--no-plots", "--out", (dir / "out").string()});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::vector<pid_t> children;
  while (children.empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    children = ChildrenOf(eval.pid());
  }
  ASSERT_EQ(children.size(), 1u) << "the eval did not start its first run";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  eval.Signal(SIGTERM);
  const ChildResult stopped = eval.Wait(std::chrono::seconds(60));
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("interrupted; 2 runs not started"), std::string::npos) << stopped.err;

  const SuiteSummary summary = ReadSummaryJson(dir / "out" / "summary.json");
  ASSERT_EQ(summary.runs.size(), 1u);
  EXPECT_EQ(summary.runs[0].status, "interrupted") << summary.runs[0].message;
  EXPECT_EQ(summary.runs[0].seed, 1u);
  EXPECT_EQ(summary.missing_runs, 2);
  EXPECT_NE(ReadText(dir / "out" / "summary.md").find("**2 missing**"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out" / "runs" / "flat" / "baseline" / "seed-2"));
}

TEST(EvalCommandTest, RefusesBadArgumentsAndBadSuitesWithTheirReasons) {
  const fs::path dir = EvalTempDir("bad");
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string message;
  };
  WriteTextFile(dir / "bad.yaml", "name: bad\nseeds: 1\nvariants: [baseline]\nscenarios: []\n");
  const std::string smoke = "config/suites/smoke.yaml";
  const std::vector<Case> cases = {
      {{"eval"}, 2, "eval needs a SUITE file"},
      {{"eval", smoke, "--jobs", "0"}, 2, "--jobs 0: not an integer in [1, 1024]"},
      {{"eval", smoke, "--shard", "3/2"}, 2, "--shard 3/2: not K/N"},
      {{"eval", smoke, "--frobnicate"}, 2, "unknown option --frobnicate"},
      {{"eval", "--merge"}, 2, "--merge needs the shards' output folders"},
      {{"eval", "--merge", "a", "--shard", "1/2"}, 2, "--merge takes only --out and --no-plots"},
      {{"eval", "--merge", dir.string()}, 1, "no summary.json"},
      {{"eval", "nowhere.yaml"}, 1, "nowhere.yaml"},
      {{"eval", (dir / "bad.yaml").string()}, 1, "bad.yaml:4: scenarios: wrong length"},
      {{"eval", smoke, "--config", dir.string()}, 1, "robot.yaml"},
      {{"run", "config/scenarios/flat.yaml", "--variant", "probing"}, 2,
       "--variant probing: unknown (allowed: baseline, probe-blind, probe-map)"},
      {{"run", "config/scenarios/flat.yaml", "--controller", "wbc", "--variant", "baseline"}, 2,
       "--variant selects the daemon controller's walk"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.front() + " " + (c.args.size() > 1 ? c.args[1] : ""));
    const ChildResult p = RunSim(c.args);
    EXPECT_EQ(p.exit_code, c.code) << p.err;
    EXPECT_NE(p.err.find(c.message), std::string::npos) << p.err;
  }
  const ChildResult help = RunSim({"eval", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: surefoot-sim eval SUITE"), std::string::npos);
}

// Each way of choosing the walk, as the run's own record says it walked (metrics.json's
// "variant", the probing record's "walk" and whether its VFA was given the map).
TEST(EvalCommandTest, RunsWalkAsTheVariantOrElseTheScenarioAndNoProbeSay) {
  const fs::path dir = EvalTempDir("variant");
  // flat.yaml with walk.probe false.
  std::string text = ReadText(testing::kSource / "config" / "scenarios" / "flat.yaml");
  const std::size_t at = text.find("  probe: true");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "  probe: false");
  WriteTextFile(dir / "flat_no_probe.yaml", text);
  const std::string flat = "config/scenarios/flat.yaml";
  const std::string no_probe = (dir / "flat_no_probe.yaml").string();
  struct Case {
    std::vector<std::string> args;
    std::string variant;  // metrics.json's
    std::string walk;     // its probing record's
    bool use_map = false;  // its VFA record's
  };
  const std::vector<Case> cases = {
      {{flat}, "probe-blind", "probing"},
      {{flat, "--no-probe"}, "baseline", "baseline"},
      {{flat, "--variant", "baseline"}, "baseline", "baseline"},
      {{flat, "--variant", "probe-blind"}, "probe-blind", "probing"},
      {{flat, "--no-probe", "--variant", "baseline"}, "baseline", "baseline"},
      {{no_probe}, "baseline", "baseline"},
      {{no_probe, "--variant", "probe-blind"}, "probe-blind", "probing"},
      {{flat, "--variant", "probe-map"}, "probe-map", "probing", true},
      {{flat, "--map"}, "probe-map", "probing", true},
      {{flat, "--blind"}, "probe-blind", "probing"},
  };
  int k = 0;
  for (const Case& c : cases) {
    std::string trace;
    for (const std::string& arg : c.args) trace += arg + " ";
    SCOPED_TRACE(trace);
    const fs::path out = dir / ("run" + std::to_string(k++));
    std::vector<std::string> args{"run"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    for (const char* extra : {"--duration", "1", "--quiet", "--out"}) args.push_back(extra);
    args.push_back(out.string());
    const ChildResult run = RunSim(args);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const YAML::Node metrics = ReadJsonFile(out / "metrics.json");
    EXPECT_EQ(metrics["variant"].as<std::string>(), c.variant);
    ASSERT_TRUE(metrics["probing"].IsMap());
    EXPECT_EQ(metrics["probing"]["walk"].as<std::string>(), c.walk);
    EXPECT_EQ(metrics["probing"]["vfa"]["use_map"].as<bool>(), c.use_map);
  }
  const ChildResult both = RunSim({"run", flat, "--no-probe", "--variant", "probe-blind",
                                   "--duration", "1", "--out", (dir / "both").string()});
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("--no-probe and --variant probe-blind contradict each other"),
            std::string::npos)
      << both.err;
  EXPECT_FALSE(fs::exists(dir / "both" / "metrics.json"));
}

}  // namespace
}  // namespace surefoot::sim
