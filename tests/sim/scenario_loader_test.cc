// Scenario files: the shipped ones load and build; bad ones are refused with messages that name
// the file, line, key path, value and what is allowed.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "config/yaml_reader.h"
#include "sim/scenario.h"
#include "sim/terrain.h"
#include "tests/sim/terrain_test_world.h"

namespace surefoot::sim {
namespace {

std::filesystem::path ScenarioFile(const std::string& name) {
  return std::filesystem::path(SUREFOOT_SOURCE_DIR) / "config" / "scenarios" / (name + ".yaml");
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, LoadsAndBuilds) {
  const Scenario s = LoadScenario(ScenarioFile(GetParam()));
  EXPECT_EQ(s.name, GetParam());
  EXPECT_GT(s.course_length, s.start.x);
  testing::TestWorld w;
  const Terrain& t = w.Build(s.terrain, s.default_seed);
  EXPECT_FALSE(t.geoms().empty());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenario,
                         ::testing::Values("flat", "steps", "planks", "planks_missing", "rocks", "foam",
                                           "three_leg_stance"));

TEST(ScenarioLoader, PlanksFileIsThePapersPlatform) {
  const Scenario s = LoadScenario(ScenarioFile("planks"));
  const auto& p = std::get<PlankFieldSpec>(s.terrain.field);
  EXPECT_EQ(p.rows, 4);
  EXPECT_DOUBLE_EQ(p.plank_length, 0.25);
  EXPECT_DOUBLE_EQ(p.plank_width, 0.20);
  EXPECT_DOUBLE_EQ(p.spring_preload.min, 35.0);
  EXPECT_DOUBLE_EQ(p.spring_preload.max, 55.0);
  EXPECT_DOUBLE_EQ(s.terrain.friction, 0.5);
  EXPECT_EQ(s.duration, std::chrono::seconds(2400));
  EXPECT_EQ(s.elevation_map.rays_per_cell_side, 2);
  // The robot starts on the deck, before the field (row 0 begins at x >= 0.95).
  testing::TestWorld w;
  const Terrain& t = w.Build(s.terrain, s.default_seed);
  EXPECT_DOUBLE_EQ(t.NominalHeightAt(s.start.x, s.start.y), p.top_height);
  EXPECT_LT(s.start.x + 0.3, p.start_x.min);
}

// A minimal valid file; each test below breaks one thing in it.
const std::string kValid = R"(name: test
seed: 3
duration: 10
course_length: 2.0
friction: 0.5
start: {x: 0.0, y: 0.0, yaw: 0.0}
elevation_map:
  length: 1.0
  width: 1.0
  resolution: 0.05
  rate_hz: 10
  noise_stddev: 0.0
  rays_per_cell_side: 1
  max_height: 0.5
  max_depth: 1.0
terrain:
  type: planks
  start_x: 1.0
  rows: 2
  plank_length: 0.25
  plank_width: 0.2
  plank_thickness: 0.018
  plank_mass: 0.6
  gap: 0.005
  beam_width: 0.1
  top_height: 0.12
  spring_stiffness: {min: 800, max: 1200}
  spring_preload: 40
  spring_damping: 5
  max_tilt: 0.5
  tilted_threshold: 0.035
  missing: [1]
  missing_share: 0.0
  deck: {length_before: 1.0, length_after: 1.0, width: 0.8}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The message ParseScenario refuses `text` with.
std::string Refusal(const std::string& text) {
  try {
    ParseScenario(text, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ScenarioLoader, ValidTextLoads) {
  const Scenario s = ParseScenario(kValid, "test.yaml");
  const auto& p = std::get<PlankFieldSpec>(s.terrain.field);
  EXPECT_EQ(s.default_seed, 3u);
  EXPECT_DOUBLE_EQ(p.spring_stiffness.min, 800.0);
  EXPECT_DOUBLE_EQ(p.spring_stiffness.max, 1200.0);
  EXPECT_DOUBLE_EQ(p.spring_preload.min, 40.0);  // a scalar is a range of one value
  EXPECT_DOUBLE_EQ(p.spring_preload.max, 40.0);
  EXPECT_EQ(p.missing, std::vector<int>{1});
}

TEST(ScenarioLoader, RefusesAnUnknownKey) {
  EXPECT_EQ(Refusal(Replace(kValid, "  gap: 0.005\n", "  gap: 0.005\n  gaps: 0.005\n")),
            "test.yaml:25: terrain.gaps: unknown key: got gaps, allowed one of {type, start_x, rows, "
            "plank_length, plank_width, plank_thickness, plank_mass, gap, beam_width, top_height, "
            "spring_stiffness, spring_preload, spring_damping, max_tilt, tilted_threshold, missing, "
            "missing_share, deck}");
}

TEST(ScenarioLoader, RefusesAMissingKey) {
  EXPECT_EQ(Refusal(Replace(kValid, "  max_tilt: 0.5\n", "")),
            "test.yaml:16: terrain.max_tilt: missing required key: got nothing, allowed a number in (0, 1.5]");
}

TEST(ScenarioLoader, RefusesAWrongType) {
  EXPECT_EQ(Refusal(Replace(kValid, "rows: 2", "rows: two")),
            "test.yaml:19: terrain.rows: wrong type: got two, allowed an integer in [1, 100]");
}

TEST(ScenarioLoader, RefusesARangeOfTheWrongType) {
  EXPECT_EQ(Refusal(Replace(kValid, "spring_preload: 40", "spring_preload: [40, 50]")),
            "test.yaml:28: terrain.spring_preload: wrong type: got a list of 2, allowed a number in "
            "[0, 10000] or {min: a, max: b} with a <= b, both in it");
}

TEST(ScenarioLoader, RefusesAPlankNamedTwiceInMissing) {
  EXPECT_EQ(Refusal(Replace(kValid, "missing: [1]", "missing: [1, 1]")),
            "test.yaml:32: terrain.missing: a plank named twice: got 1, allowed each plank index "
            "at most once");
}

TEST(ScenarioLoader, RefusesAValueOutOfRange) {
  EXPECT_EQ(Refusal(Replace(kValid, "friction: 0.5", "friction: 7")),
            "test.yaml:5: friction: out of range: got 7, allowed [0, 5]");
}

TEST(ScenarioLoader, RefusesARangeBoundOutOfRange) {
  EXPECT_EQ(Refusal(Replace(kValid, "{min: 800, max: 1200}", "{min: -800, max: 1200}")),
            "test.yaml:27: terrain.spring_stiffness.min: out of range: got -800, allowed [0, 1e+06]");
}

TEST(ScenarioLoader, RefusesMinAboveMax) {
  EXPECT_EQ(Refusal(Replace(kValid, "{min: 800, max: 1200}", "{min: 1300, max: 1200}")),
            "test.yaml:27: terrain.spring_stiffness.min: min > max: got 1300 > 1200, allowed min <= max");
}

TEST(ScenarioLoader, RefusesAnUnknownTerrainType) {
  EXPECT_EQ(Refusal(Replace(kValid, "type: planks", "type: stairs")),
            "test.yaml:17: terrain.type: not an allowed choice: got stairs, allowed one of {flat, "
            "steps, planks, rocks, foam}");
}

TEST(ScenarioLoader, RefusesAPlankIndexOffTheField) {
  EXPECT_EQ(Refusal(Replace(kValid, "missing: [1]", "missing: [4]")),
            "test.yaml:32: terrain.missing[0]: out of range: got 4, allowed [0, 3]");
}

TEST(ScenarioLoader, RefusesKeysOfAnotherTerrainType) {
  EXPECT_EQ(Refusal(Replace(kValid, "  type: planks\n", "  type: flat\n")).substr(0, 58),
            "test.yaml:18: terrain.start_x: unknown key: got start_x, a");
}

TEST(ScenarioLoader, RefusesMoreRocksThanFit) {
  const std::string rocks = kValid.substr(0, kValid.find("terrain:")) + R"(terrain:
  type: rocks
  start_x: 1.0
  length: 1.0
  width: 1.0
  count: 40
  size: {min: 0.05, max: 0.12}
  mass: 1.0
  sphere_share: 0.0
  rolling_damping: 0.02
)";
  EXPECT_EQ(Refusal(rocks),
            "test.yaml:21: terrain.count: rocks do not fit the field: got 40, allowed at most 25 "
            "rocks of size up to 0.12 m in 1 x 1 m");
}

// ---- foot_lifts (the WBC's three-leg stances) ----

const std::string kLifts = kValid + R"(foot_lifts:
  - {leg: FL, start: 2.0, hold: 1.5}
  - {leg: RR, start: 5.0, hold: 1.0}
)";

TEST(ScenarioLoader, FootLiftsLoadInOrder) {
  const Scenario s = ParseScenario(kLifts, "test.yaml");
  ASSERT_EQ(s.foot_lifts.size(), 2u);
  EXPECT_EQ(s.foot_lifts[0].leg, 1);
  EXPECT_EQ(s.foot_lifts[0].start, std::chrono::seconds(2));
  EXPECT_EQ(s.foot_lifts[0].hold, std::chrono::milliseconds(1500));
  EXPECT_EQ(s.foot_lifts[1].leg, 2);
  EXPECT_EQ(s.foot_lifts[1].start, std::chrono::seconds(5));
}

TEST(ScenarioLoader, FootLiftsAreOptional) {
  EXPECT_TRUE(ParseScenario(kValid, "test.yaml").foot_lifts.empty());
}

TEST(ScenarioLoader, RefusesAnUnknownLeg) {
  EXPECT_EQ(Refusal(Replace(kLifts, "leg: FL", "leg: LF")),
            "test.yaml:36: foot_lifts[0].leg: not an allowed choice: got LF, allowed one of {FR, "
            "FL, RR, RL}");
}

TEST(ScenarioLoader, RefusesALiftThatStartsAtTheEndOfTheRun) {
  EXPECT_EQ(Refusal(Replace(kLifts, "start: 5.0", "start: 10")),
            "test.yaml:37: foot_lifts[1].start: out of range: got 10, allowed [0, 10)");
}

TEST(ScenarioLoader, RefusesLiftsOutOfOrder) {
  EXPECT_EQ(Refusal(Replace(kLifts, "start: 5.0", "start: 1.0")),
            "test.yaml:37: foot_lifts[1].start: before the previous lift's start: got 1, allowed "
            ">= 2 (lifts in order)");
}

TEST(ScenarioLoader, RefusesAZeroHold) {
  EXPECT_EQ(Refusal(Replace(kLifts, "hold: 1.5", "hold: 0")),
            "test.yaml:36: foot_lifts[0].hold: out of range: got 0, allowed (0, 3600]");
}

TEST(ScenarioLoader, RefusesAnUnknownLiftKey) {
  EXPECT_EQ(Refusal(Replace(kLifts, "hold: 1.5}", "hold: 1.5, height: 0.1}")),
            "test.yaml:36: foot_lifts[0].height: unknown key: got height, allowed one of {leg, "
            "start, hold}");
}

TEST(ScenarioLoader, RefusesAnEmptyLiftList) {
  const std::string empty = kValid + "foot_lifts: []\n";
  EXPECT_EQ(Refusal(empty), "test.yaml:35: foot_lifts: wrong length: got a list of 0, allowed a list of 1..64 maps");
}

// ---- walk (the operator's walk for the daemon controller) ----

const std::string kWalk = kValid + R"(walk:
  start: 2.0
  direction: [0.6, 0.8]
)";

TEST(ScenarioLoader, WalkLoadsWithItsDirectionNormalised) {
  const Scenario s = ParseScenario(Replace(kWalk, "[0.6, 0.8]", "[0.3, 0.4]"), "test.yaml");
  ASSERT_TRUE(s.walk.has_value());
  EXPECT_EQ(s.walk->start, std::chrono::seconds(2));
  EXPECT_DOUBLE_EQ(s.walk->direction_B[0], 0.6);
  EXPECT_DOUBLE_EQ(s.walk->direction_B[1], 0.8);
}

TEST(ScenarioLoader, WalkIsOptional) {
  EXPECT_FALSE(ParseScenario(kValid, "test.yaml").walk.has_value());
}

TEST(ScenarioLoader, RefusesAWalkThatStartsAtTheEndOfTheRun) {
  EXPECT_EQ(Refusal(Replace(kWalk, "start: 2.0", "start: 10")),
            "test.yaml:36: walk.start: out of range: got 10, allowed [0, 10)");
}

TEST(ScenarioLoader, RefusesAWalkDirectionTooShortToGiveADirection) {
  EXPECT_EQ(Refusal(Replace(kWalk, "[0.6, 0.8]", "[0.05, 0.0]")),
            "test.yaml:37: walk.direction: too short to give a direction: got [0.05, 0], "
            "allowed a norm >= 0.1");
}

TEST(ScenarioLoader, RefusesAWalkDirectionOutOfRange) {
  EXPECT_EQ(Refusal(Replace(kWalk, "[0.6, 0.8]", "[2.0, 0.0]")),
            "test.yaml:37: walk.direction[0]: out of range: got 2.0, allowed [-1, 1]");
}

TEST(ScenarioLoader, RefusesAnUnknownWalkKey) {
  EXPECT_EQ(Refusal(kWalk + "  speed: 0.1\n"),
            "test.yaml:38: walk.speed: unknown key: got speed, allowed one of {start, direction, probe}");
}

TEST(ScenarioLoader, RefusesAMissingFile) {
  try {
    LoadScenario(ScenarioFile("no_such_scenario"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.problem(), "cannot open file");
    EXPECT_NE(std::string(e.what()).find("no_such_scenario.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace surefoot::sim
