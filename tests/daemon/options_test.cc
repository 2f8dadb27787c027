#include "daemon/options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <initializer_list>

#include <stdexcept>
#include <string>
#include <vector>

namespace surefoot::daemon {
namespace {

Options Parse(std::initializer_list<const char*> args) {
  std::vector<const char*> argv(args.size() + 1, "surefootd");
  std::copy(args.begin(), args.end(), argv.begin() + 1);
  return ParseOptions(static_cast<int>(argv.size()), argv.data());
}

std::string Refusal(std::initializer_list<const char*> args) {
  try {
    Parse(args);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(OptionsTest, DefaultsAreSimWithTheRepositoryConfig) {
  const Options options = Parse({});
  EXPECT_EQ(options.hal, "sim");
  EXPECT_EQ(options.config_dir, "config");
  EXPECT_EQ(options.scenario, "config/scenarios/flat.yaml");
  EXPECT_EQ(options.daemon.rt.priority, 80);
  EXPECT_FALSE(options.daemon.stand_on_start);
  EXPECT_TRUE(options.daemon.balance_after_stand_up);
  EXPECT_EQ(options.robot, "aliengo");
  EXPECT_EQ(options.telemetry_rate_hz, 50.0);
  EXPECT_FALSE(options.help);
}

TEST(OptionsTest, FlagsSetTheDaemonConfig) {
  const Options options =
      Parse({"--hal", "can", "--config", "/etc/surefoot/config", "--scenario", "planks.yaml",
             "--rt-priority", "90",
             "--rt-cpu", "0", "--mpc-priority", "0", "--mpc-cpu", "-1", "--state-segment", "",
             "--stand", "--no-lock-memory", "--robot", "dog-2", "--telemetry-rate", "20"});
  EXPECT_EQ(options.hal, "can");
  EXPECT_EQ(options.config_dir, "/etc/surefoot/config");
  EXPECT_EQ(options.scenario, "planks.yaml");
  EXPECT_EQ(options.daemon.rt.priority, 90);
  EXPECT_EQ(options.daemon.rt.cpu, 0);
  EXPECT_EQ(options.daemon.mpc.priority, 0);
  EXPECT_EQ(options.daemon.mpc.cpu, -1);
  EXPECT_TRUE(options.daemon.state_segment.empty());
  EXPECT_TRUE(options.daemon.stand_on_start);
  EXPECT_FALSE(options.daemon.lock_memory);
  EXPECT_EQ(options.robot, "dog-2");
  EXPECT_EQ(options.telemetry_rate_hz, 20.0);
}

TEST(OptionsTest, NoBalanceKeepsTheJointSpaceHold) {
  EXPECT_FALSE(Parse({"--no-balance"}).daemon.balance_after_stand_up);
}

TEST(OptionsTest, RobotNameComesFromTheEnvironmentUnlessGiven) {
  setenv("SUREFOOT_ROBOT", "dog-7", 1);
  const std::string from_environment = Parse({}).robot;
  const std::string from_flag = Parse({"--robot", "dog-8"}).robot;
  unsetenv("SUREFOOT_ROBOT");
  EXPECT_EQ(from_environment, "dog-7");
  EXPECT_EQ(from_flag, "dog-8");
}

TEST(OptionsTest, NonNumericTelemetryRateIsRefused) {
  EXPECT_EQ(Refusal({"--telemetry-rate", "fast"}), "--telemetry-rate takes a number, not \"fast\"");
}

TEST(OptionsTest, MapSourceDefaultsToTheHalsOwnAndIsChecked) {
  EXPECT_EQ(Parse({}).map_source, "sim");
  EXPECT_EQ(Parse({"--hal", "can"}).map_source, "dds");
  EXPECT_EQ(Parse({"--map-source", "dds"}).map_source, "dds");
  EXPECT_EQ(Parse({"--map-source", "none"}).map_source, "none");
  EXPECT_EQ(Refusal({"--map-source", "lidar"}), "--map-source takes sim, dds or none, not \"lidar\"");
  EXPECT_EQ(Refusal({"--hal", "can", "--map-source", "sim"}),
            "--map-source sim needs --hal sim (the simulated world)");
}

TEST(OptionsTest, UnknownHalIsRefused) {
  EXPECT_EQ(Refusal({"--hal", "ethercat"}), "--hal takes sim or can, not \"ethercat\"");
}

TEST(OptionsTest, NonIntegerPriorityIsRefused) {
  EXPECT_EQ(Refusal({"--rt-priority", "high"}), "--rt-priority takes an integer, not \"high\"");
}

TEST(OptionsTest, PriorityOutOfRangeIsRefusedByTheConfigCheck) {
  EXPECT_EQ(Refusal({"--rt-priority", "120"}),
            "daemon.rt.priority = 120 is out of range: 0 (ordinary scheduling) or 1..99 "
            "(SCHED_FIFO)");
}

TEST(OptionsTest, UnknownOptionAndMissingValueAreRefused) {
  EXPECT_EQ(Refusal({"--fast"}), "unknown option \"--fast\"");
  EXPECT_EQ(Refusal({"--config"}), "--config needs a value");
}

TEST(OptionsTest, BadSegmentNameIsRefused) {
  EXPECT_EQ(Refusal({"--state-segment", "state"}),
            "state segment name \"state\" is invalid: \"/\" then 1..254 characters without \"/\"");
}

}  // namespace
}  // namespace surefoot::daemon
