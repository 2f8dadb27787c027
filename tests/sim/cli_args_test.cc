// surefoot-sim's argument reader (sim/cli_args.h), shared by run, eval and vfa: "--flag value"
// and "--flag=value" alike, and the errors that name the flag and the value.

#include "sim/cli_args.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace surefoot::sim {
namespace {

TEST(ArgReaderTest, ReadsFlagsWithValuesInBothFormsAndPositionalArguments) {
  const std::vector<std::string> args{"--seed", "3", "--out=/tmp/a=b", "planks.yaml", "--quiet",
                                      "-"};
  ArgReader reader(args);
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "--seed");
  EXPECT_FALSE(reader.has_inline_value());
  EXPECT_EQ(reader.Value(), "3");
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "--out");  // split at the first '=' only
  EXPECT_TRUE(reader.has_inline_value());
  EXPECT_EQ(reader.Value(), "/tmp/a=b");
  EXPECT_EQ(reader.arg(), "--out=/tmp/a=b");
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "planks.yaml");
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "--quiet");
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "-");
  EXPECT_FALSE(reader.Next());
  EXPECT_FALSE(reader.Next());
}

TEST(ArgReaderTest, AFlagWithoutItsValueIsAUsageErrorNamingIt) {
  const std::vector<std::string> args{"--duration"};
  ArgReader reader(args);
  ASSERT_TRUE(reader.Next());
  try {
    reader.Value();
    FAIL() << "no error";
  } catch (const UsageError& error) {
    EXPECT_STREQ(error.what(), "--duration needs a value");
  }
  const std::vector<std::string> none;
  ArgReader empty(none);
  EXPECT_FALSE(empty.Next());
}

TEST(ArgReaderTest, AnEmptyInlineValueIsAValueNotTheNextArgument) {
  const std::vector<std::string> args{"--out=", "planks.yaml"};
  ArgReader reader(args);
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.Value(), "");
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.flag(), "planks.yaml");
}

TEST(CliNumbersTest, SeedsAndPositiveNumbersAreParsedOrRefusedWithFlagAndValue) {
  EXPECT_EQ(ParseSeed("--seed", "0"), 0u);
  EXPECT_EQ(ParseSeed("--seed", "18446744073709551615"), 18446744073709551615u);
  for (const char* bad : {"", "-1", "1.5", "3x", "18446744073709551616", " 3"}) {
    try {
      ParseSeed("--seed", bad);
      ADD_FAILURE() << "accepted seed '" << bad << "'";
    } catch (const UsageError& error) {
      EXPECT_EQ(std::string(error.what()),
                std::string("--seed ") + bad + ": not a non-negative integer");
    }
  }
  EXPECT_DOUBLE_EQ(ParsePositive("--duration", "12.5"), 12.5);
  EXPECT_DOUBLE_EQ(ParsePositive("--duration", "1e-3"), 1e-3);
  for (const char* bad : {"", "0", "-2", "nan", "inf", "1e999", "5s"}) {
    try {
      ParsePositive("--duration", bad);
      ADD_FAILURE() << "accepted duration '" << bad << "'";
    } catch (const UsageError& error) {
      EXPECT_EQ(std::string(error.what()),
                std::string("--duration ") + bad + ": not a positive number");
    }
  }
}

}  // namespace
}  // namespace surefoot::sim
