// config/sim.yaml: the shipped file is valid and says what the defaults say; bad files are
// refused with the file, key, value and range.

#include "sim/sim_config.h"

#include <gtest/gtest.h>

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
