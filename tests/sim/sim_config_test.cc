// config/sim.yaml: the shipped file is valid and says what the defaults say; bad files are
// refused with the file, key, value and range.

#include "sim/sim_config.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

std::string RefusalOf(const std::string& yaml) {
  try {
    ParseSimConfig(yaml, "sim.yaml");
  } catch (const config::ConfigError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(SimConfigTest, ShippedFileMatchesTheDefaults) {
  const SimConfig file = LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml");
  const SimConfig defaults = DefaultSimConfig();
  EXPECT_EQ(file.world.time_step, defaults.world.time_step);
  EXPECT_EQ(file.world.solver_iterations, defaults.world.solver_iterations);
  EXPECT_EQ(file.world.contact.stiffness_n_per_m, defaults.world.contact.stiffness_n_per_m);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(file.motors[i].no_load_speed_radps, defaults.motors[i].no_load_speed_radps);
    EXPECT_EQ(file.motors[i].full_torque_speed_radps, defaults.motors[i].full_torque_speed_radps);
    EXPECT_EQ(file.motors[i].coulomb_friction_nm, defaults.motors[i].coulomb_friction_nm);
  }
  EXPECT_EQ(file.sensors.position_bits, defaults.sensors.position_bits);
  EXPECT_EQ(file.sensors.gyro_bias_radps, defaults.sensors.gyro_bias_radps);
  EXPECT_EQ(file.evaluation.fall_max_tilt_deg, defaults.evaluation.fall_max_tilt_deg);
  EXPECT_EQ(file.world.self_collision, defaults.world.self_collision);
  EXPECT_EQ(file.evaluation.fall_min_height_m, defaults.evaluation.fall_min_height_m);
  EXPECT_EQ(file.evaluation.fall_rest_weight_share, defaults.evaluation.fall_rest_weight_share);
  EXPECT_EQ(file.evaluation.fall_rest_time_constant_s,
            defaults.evaluation.fall_rest_time_constant_s);
  EXPECT_EQ(file.evaluation.trap_min_force_n, defaults.evaluation.trap_min_force_n);
  EXPECT_EQ(file.evaluation.episode_merge_gap_s, defaults.evaluation.episode_merge_gap_s);
}

TEST(SimConfigTest, ReadsTheEvaluationAndSelfCollisionKeys) {
  const SimConfig config = ParseSimConfig(
      "world:\n  self_collision: false\nevaluation:\n  fall_rest_weight_share: 0.35\n"
      "  fall_rest_time_constant_s: 0.5\n  trap_min_force_n: 4\n  episode_merge_gap_s: 0\n",
      "sim.yaml");
  EXPECT_FALSE(config.world.self_collision);
  EXPECT_DOUBLE_EQ(config.evaluation.fall_rest_weight_share, 0.35);
  EXPECT_DOUBLE_EQ(config.evaluation.fall_rest_time_constant_s, 0.5);
  EXPECT_DOUBLE_EQ(config.evaluation.trap_min_force_n, 4.0);
  EXPECT_DOUBLE_EQ(config.evaluation.episode_merge_gap_s, 0.0);
}

// Each new key, out of range or of the wrong type: file, line, key, value and allowed range.
TEST(SimConfigTest, RefusesBadEvaluationAndSelfCollisionValuesNamingThem) {
  struct Case {
    std::string yaml;
    std::string where, got, allowed;
  };
  const std::vector<Case> cases = {
      {"world:\n  self_collision: maybe\n", "sim.yaml:2: world.self_collision", "maybe",
       "true or false"},
      {"evaluation:\n  fall_rest_weight_share: 0\n",
       "sim.yaml:2: evaluation.fall_rest_weight_share", "got 0", "(0, 1]"},
      {"evaluation:\n  fall_rest_weight_share: 1.5\n",
       "sim.yaml:2: evaluation.fall_rest_weight_share", "got 1.5", "(0, 1]"},
      {"evaluation:\n  stop_on_fall: true\n  fall_rest_time_constant_s: -1\n",
       "sim.yaml:3: evaluation.fall_rest_time_constant_s", "got -1", "(0, 10]"},
      {"evaluation:\n  trap_min_force_n: 0\n", "sim.yaml:2: evaluation.trap_min_force_n",
       "got 0", "(0, 1000]"},
      {"evaluation:\n  episode_merge_gap_s: 11\n", "sim.yaml:2: evaluation.episode_merge_gap_s",
       "got 11", "[0, 10]"},
      {"evaluation:\n  trap_min_force_n: .nan\n", "sim.yaml:2: evaluation.trap_min_force_n",
       "nan", "(0, 1000]"},
  };
  for (const Case& c : cases) {
    const std::string message = RefusalOf(c.yaml);
    EXPECT_NE(message.find(c.where), std::string::npos) << c.yaml << " -> " << message;
    EXPECT_NE(message.find(c.got), std::string::npos) << c.yaml << " -> " << message;
    EXPECT_NE(message.find(c.allowed), std::string::npos) << c.yaml << " -> " << message;
  }
}

TEST(SimConfigTest, TorqueLimitsDefaultToTheUrdfsEfforts) {
  const SimHardwareConfig hardware = MakeSimHardwareConfig(DefaultSimConfig(), testing::Aliengo());
  EXPECT_DOUBLE_EQ(hardware.motors[0].torque_limit_nm, 35.278);
  EXPECT_DOUBLE_EQ(hardware.motors[11].torque_limit_nm, 44.4);
}

TEST(SimConfigTest, AGivenTorqueLimitOverridesTheUrdf) {
  const SimConfig config =
      ParseSimConfig("motors:\n  calf:\n    torque_limit_nm: 30\n", "sim.yaml");
  const SimHardwareConfig hardware = MakeSimHardwareConfig(config, testing::Aliengo());
  EXPECT_DOUBLE_EQ(hardware.motors[2].torque_limit_nm, 30.0);
  EXPECT_DOUBLE_EQ(hardware.motors[1].torque_limit_nm, 35.278);
}

TEST(SimConfigTest, RefusesAnUnknownKey) {
  EXPECT_NE(
      RefusalOf("world:\n  solver_iteration: 20\n").find("sim.yaml:2: world.solver_iteration"),
      std::string::npos)
      << RefusalOf("world:\n  solver_iteration: 20\n");
}

TEST(SimConfigTest, RefusesAnOutOfRangeValueWithTheRange) {
  const std::string message = RefusalOf("world:\n  time_step_s: 0.5\n");
  EXPECT_NE(message.find("sim.yaml:2: world.time_step_s"), std::string::npos) << message;
  EXPECT_NE(message.find("got 0.5"), std::string::npos) << message;
  EXPECT_NE(message.find("allowed [1e-04, 0.01]"), std::string::npos) << message;
}

TEST(SimConfigTest, RefusesACurveKneeAboveTheNoLoadSpeed) {
  const std::string message =
      RefusalOf("motors:\n  hip:\n    no_load_speed_radps: 20\n    full_torque_speed_radps: 25\n");
  EXPECT_NE(message.find("motors.hip.full_torque_speed_radps"), std::string::npos) << message;
  EXPECT_NE(message.find("got 25"), std::string::npos) << message;
}

}  // namespace
}  // namespace surefoot::sim
