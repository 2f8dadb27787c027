// `surefoot-sim run --controller wbc` end to end: the program stands the robot up, hands it to the
// WBC, performs a scenario's foot lift (three-leg stance) and reports what the WBC did in
// metrics.json; and its refusals of a bad --controller and of foot lifts for the daemon.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>

namespace surefoot::wbc {
namespace {

const std::filesystem::path kSource = SUREFOOT_SOURCE_DIR;

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The number after `"key": ` in a JSON text (the first occurrence); NaN if there is none.
double JsonNumber(const std::string& json, const std::string& key) {
  std::smatch match;
  if (!std::regex_search(json, match, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::stod(match[1]);
}

class WbcSimRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("surefoot_wbc_sim_run_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The shipped flat scenario, `duration_s` long, with `lifts` (YAML text) appended.
  std::filesystem::path WriteScenario(double duration_s, const std::string& lifts) {
    std::string text = ReadText(kSource / "config" / "scenarios" / "flat.yaml");
    const std::string from = "duration: 60";
    text.replace(text.find(from), from.size(), "duration: " + std::to_string(duration_s));
    const auto path = dir_ / "scenario.yaml";
    std::ofstream(path) << text << lifts;
    return path;
  }

  // Runs surefoot-sim run with `arguments`; returns its exit code, stderr in err_.
  int Run(const std::string& arguments) {
    const std::string command = std::string(SUREFOOT_SIM) + " run " + arguments + " --config " +
                                (kSource / "config").string() + " --out " +
                                (dir_ / "out").string() + " --quiet 2> " +
                                (dir_ / "stderr.txt").string() + " > /dev/null";
    const int status = std::system(command.c_str());
    err_ = ReadText(dir_ / "stderr.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::filesystem::path dir_;
  std::string err_;
};

TEST_F(WbcSimRunTest, WbcLiftsAFootInsideTheSupportTriangleAndPutsItDown) {
  const auto scenario =
      WriteScenario(9.0, "foot_lifts:\n  - {leg: RL, start: 3.0, hold: 1.0}\n");
  ASSERT_EQ(Run(scenario.string() + " --controller wbc"), 0) << err_;
  const std::string json = ReadText(dir_ / "out" / "metrics.json");
  std::printf("%s", json.c_str());
  EXPECT_NE(json.find("\"controller\": \"wbc\""), std::string::npos);
  EXPECT_EQ(JsonNumber(json, "falls"), 0.0);
  EXPECT_GT(JsonNumber(json, "standing_s"), 0.5);
  EXPECT_LT(JsonNumber(json, "stand_height_max_error_m"), 0.01);
  EXPECT_EQ(JsonNumber(json, "foot_lifts_requested"), 1.0);
  EXPECT_NE(json.find("{\"leg\": \"RL\""), std::string::npos) << json;
  EXPECT_GE(JsonNumber(json, "held_s"), 1.0);
  EXPECT_GT(JsonNumber(json, "max_clearance_m"), 0.05);
  // The configured margin is 5 cm; the true CoM stays well inside the triangle.
  EXPECT_GT(JsonNumber(json, "min_com_margin_m"), 0.02);
  EXPECT_NE(json.find("\"completed\": true"), std::string::npos) << json;
}

TEST_F(WbcSimRunTest, UnknownControllerIsAUsageError) {
  const auto scenario = WriteScenario(1.0, "");
  EXPECT_EQ(Run(scenario.string() + " --controller mpc"), 2);
  EXPECT_NE(err_.find("--controller mpc: unknown (allowed: daemon, wbc)"), std::string::npos)
      << err_;
}

TEST_F(WbcSimRunTest, DaemonControllerRefusesFootLifts) {
  const auto scenario =
      WriteScenario(5.0, "foot_lifts:\n  - {leg: FR, start: 3.0, hold: 1.0}\n");
  EXPECT_EQ(Run(scenario.string() + " --controller daemon"), 1);
  EXPECT_NE(err_.find("has foot_lifts, which only --controller wbc performs"), std::string::npos)
      << err_;
}

}  // namespace
}  // namespace surefoot::wbc
