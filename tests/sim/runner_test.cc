// surefoot-sim's command line and the scenario runner: arguments, exit codes, a clean stop, the
// files a run writes, determinism, fall detection.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/controller.h"
#include "sim/daemon_controller.h"
#include "sim/scenario_runner.h"

namespace surefoot::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kFlat = SUREFOOT_SOURCE_DIR "/config/scenarios/flat.yaml";
const fs::path kConfig = SUREFOOT_SOURCE_DIR "/config";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(SUREFOOT_BINARY_DIR) / "tests_output" / name;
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

struct Cli {
  int code = 0;
  std::string out;
  std::string err;
};

Cli RunCli(const std::vector<std::string>& args, const std::atomic<bool>* stop = nullptr) {
  std::ostringstream out, err;
  Cli result;
  result.code = RunCommandLine(args, MakeDaemonController, out, err, stop);
  result.out = out.str();
  result.err = err.str();
  return result;
}

RunOptions FlatRun(const fs::path& out, double duration_s, std::uint64_t seed) {
  RunOptions options;
  options.scenario = kFlat;
  options.out_dir = out;
  options.duration_s = duration_s;
  options.seed = seed;
  options.config_dir = kConfig;
  options.quiet = true;
  return options;
}

TEST(RunnerTest, HelpPrintsTheUsageAndSucceeds) {
  const Cli cli = RunCli({"--help"});
  EXPECT_EQ(cli.code, 0);
  EXPECT_NE(cli.out.find("usage: surefoot-sim run SCENARIO [--seed N] [--out DIR]"),
            std::string::npos);
}

TEST(RunnerTest, RunHelpPrintsTheUsageAndSucceedsWhateverElseIsGiven) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "--help"}, {"run", "-h"}, {"run", kFlat.string(), "--help"},
        {"run", "--bogus", "--help"}}) {
    const Cli cli = RunCli(args);
    EXPECT_EQ(cli.code, 0) << args.back() << cli.err;
    EXPECT_NE(cli.out.find("usage: surefoot-sim run SCENARIO"), std::string::npos);
    EXPECT_EQ(cli.err, "");
  }
}

TEST(RunnerTest, HelpDescribesTheDaemonControllersWalk) {
  const Cli cli = RunCli({"run", "--help"});
  EXPECT_EQ(cli.out.find("then hold"), std::string::npos) << cli.out;
  EXPECT_NE(cli.out.find("the scenario's walk"), std::string::npos) << cli.out;
}

TEST(RunnerTest, NoCommandIsABadArgument) {
  const Cli cli = RunCli({});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("surefoot-sim: a command is needed"), std::string::npos) << cli.err;
}

TEST(RunnerTest, UnknownOptionIsABadArgumentNamedInTheMessage) {
  const Cli cli = RunCli({"run", kFlat.string(), "--sed", "3"});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("surefoot-sim run: unknown option --sed"), std::string::npos) << cli.err;
}

TEST(RunnerTest, NonNumericSeedIsABadArgument) {
  const Cli cli = RunCli({"run", kFlat.string(), "--seed", "one"});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("--seed one: not a non-negative integer"), std::string::npos) << cli.err;
}

TEST(RunnerTest, MissingScenarioIsABadArgument) {
  const Cli cli = RunCli({"run", "--seed", "3"});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("run needs a SCENARIO file"), std::string::npos) << cli.err;
}

TEST(RunnerTest, UnknownControllerIsABadArgument) {
  const Cli cli = RunCli({"run", kFlat.string(), "--controller", "trot"});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("--controller trot: unknown (allowed: daemon, wbc)"), std::string::npos)
      << cli.err;
}

TEST(RunnerTest, BadScenarioFileExitsOneWithTheLoadersMessage) {
  const fs::path dir = TempDir("bad_scenario");
  std::string text = ReadFile(kFlat);
  text.replace(text.find("duration: 60"), 12, "duration: -5");
  std::ofstream(dir / "bad.yaml") << text;
  const Cli cli = RunCli({"run", (dir / "bad.yaml").string(), "--out", (dir / "out").string(),
                          "--config", kConfig.string()});
  EXPECT_EQ(cli.code, 1);
  EXPECT_NE(cli.err.find("bad.yaml:"), std::string::npos) << cli.err;
  EXPECT_NE(cli.err.find("duration"), std::string::npos) << cli.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
}

TEST(RunnerTest, StopFlagEndsTheRunCleanlyWithWhatWasRecorded) {
  const fs::path dir = TempDir("stop");
  std::atomic<bool> stop{false};
  const RunMetrics metrics =
      RunScenario(FlatRun(dir, 10.0, 1), MakeDaemonController, &stop, [&stop](const RunMetrics& m) {
        if (m.time_s >= 1.0) stop = true;  // as SIGINT would, one simulated second in
      });
  EXPECT_EQ(metrics.outcome, Outcome::kInterrupted);
  EXPECT_DOUBLE_EQ(metrics.time_s, 1.0);
  EXPECT_EQ(metrics.telemetry_rows, 50);
  const std::string json = ReadFile(dir / "metrics.json");
  EXPECT_NE(json.find("\"outcome\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"time_s\": 1,"), std::string::npos) << json;
  const std::string csv = ReadFile(dir / "telemetry.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);  // header and 50 rows
}

TEST(RunnerTest, InterruptedCommandLineExitsWith130AndWritesMetrics) {
  const fs::path dir = TempDir("interrupted");
  std::atomic<bool> stop{true};
  const Cli cli = RunCli(
      {"run", kFlat.string(), "--out", dir.string(), "--config", kConfig.string(), "--quiet"},
      &stop);
  EXPECT_EQ(cli.code, 130);
  EXPECT_TRUE(fs::exists(dir / "metrics.json"));
  EXPECT_NE(cli.out.find("flat: interrupted after 0.000 s"), std::string::npos) << cli.out;
}

TEST(RunnerTest, TelemetryHeaderStartsWithTimeAndRowsHaveEveryColumn) {
  const fs::path dir = TempDir("columns");
  RunScenario(FlatRun(dir, 0.2, 1), MakeDaemonController, nullptr, nullptr);
  std::istringstream csv(ReadFile(dir / "telemetry.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header.rfind("time,base_x,base_y,base_z", 0), 0u) << header;
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(row.rfind("0.020000,", 0), 0u) << row;
}

TEST(RunnerTest, SameSeedWritesIdenticalTelemetryAndAnotherSeedDoesNot) {
  const fs::path a = TempDir("seed_a"), b = TempDir("seed_b"), c = TempDir("seed_c");
  RunScenario(FlatRun(a, 1.0, 5), MakeDaemonController, nullptr, nullptr);
  RunScenario(FlatRun(b, 1.0, 5), MakeDaemonController, nullptr, nullptr);
  RunScenario(FlatRun(c, 1.0, 6), MakeDaemonController, nullptr, nullptr);
  const std::string ta = ReadFile(a / "telemetry.csv");
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_EQ(ta, ReadFile(b / "telemetry.csv"));
  EXPECT_NE(ta, ReadFile(c / "telemetry.csv"));
}

TEST(RunnerTest, TrunkBelowTheFallHeightEndsTheRunAsAFall) {
  const fs::path dir = TempDir("fall");
  for (const char* file : {"aliengo.urdf", "robot.yaml", "controller.yaml"}) {
    fs::copy_file(kConfig / file, dir / file);
  }
  std::ofstream(dir / "sim.yaml") << "evaluation:\n  fall_min_height_m: 0.5\n";  // above standing
  RunOptions options = FlatRun(dir / "out", 2.0, 1);
  options.config_dir = dir;
  const RunMetrics metrics = RunScenario(options, MakeDaemonController, nullptr, nullptr);
  EXPECT_EQ(metrics.outcome, Outcome::kFell);
  EXPECT_EQ(metrics.falls, 1);
  EXPECT_EQ(metrics.fall_reason, "height");
  EXPECT_LT(metrics.time_s, 0.01);
}

// A controller that switches every motor off: the robot collapses from its stand.
class LimpController final : public Controller {
 public:
  void Reset(const hal::RobotState&) override {}
  void Step(std::chrono::nanoseconds, const hal::RobotState&, hal::RobotCommand* command) override {
    for (hal::JointCommand& joint : command->joints) joint = hal::JointCommand{};
  }
  std::string_view name() const override { return "limp"; }
};

std::unique_ptr<Controller> MakeLimp(const ControllerContext&) {
  return std::make_unique<LimpController>();
}

// Motors off, the robot sinks onto its belly: the base falls below the fall height, then the
// trunk rests on the ground; with stop_on_fall false both are recorded, each once, in order, with
// the time it started, and metrics.json lists them and the old summary fields.
TEST(RunnerTest, CollapseRecordsEachFallCauseWithItsTime) {
  const fs::path dir = TempDir("collapse");
  for (const char* file : {"aliengo.urdf", "robot.yaml", "controller.yaml"}) {
    fs::copy_file(kConfig / file, dir / file);
  }
  std::ofstream(dir / "sim.yaml") << "evaluation:\n  stop_on_fall: false\n";
  RunOptions options = FlatRun(dir / "out", 3.0, 1);
  options.config_dir = dir;
  const RunMetrics metrics = RunScenario(options, MakeLimp, nullptr, nullptr);
  EXPECT_EQ(metrics.outcome, Outcome::kTimeOut);
  EXPECT_EQ(metrics.falls, 1);
  std::vector<std::string> causes;
  for (const FallEvent& e : metrics.fall_events) causes.push_back(e.cause);
  ASSERT_GE(causes.size(), 2u);
  EXPECT_EQ(causes[0], "height");
  EXPECT_NE(std::find(causes.begin(), causes.end(), "trunk_on_terrain"), causes.end());
  EXPECT_GT(metrics.fall_events[0].time_s, 0.05);  // it takes a moment to sink
  EXPECT_LT(metrics.fall_events[0].time_s, 1.5);
  for (std::size_t i = 1; i < metrics.fall_events.size(); ++i) {
    EXPECT_GE(metrics.fall_events[i].time_s, metrics.fall_events[i - 1].time_s);
  }
  EXPECT_EQ(metrics.fall_reason, "height");
  EXPECT_DOUBLE_EQ(metrics.fall_time_s, metrics.fall_events[0].time_s);
  EXPECT_LT(metrics.min_base_height_m, 0.1);
  const std::string json = ReadFile(dir / "out" / "metrics.json");
  EXPECT_NE(json.find("\"falls\": 1,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"fall_reason\": \"height\","), std::string::npos) << json;
  EXPECT_NE(json.find("\"fall_events\": [{\"time_s\": "), std::string::npos) << json;
  EXPECT_NE(json.find("\"cause\": \"trunk_on_terrain\", \"detail\": \"trunk carries "),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"legs_trapped\": 0,"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"leg\": \"RL\", \"part\": \"calf\", \"first_s\": "), std::string::npos)
      << json;
}

}  // namespace
}  // namespace surefoot::sim
