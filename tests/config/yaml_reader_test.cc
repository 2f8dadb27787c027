#include "config/yaml_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace surefoot::config {
namespace {

// The message of the ConfigError that `fn` throws ("" if it throws none).
template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

YamlMap Parse(const std::string& text) { return ParseYaml(text, "t.yaml"); }

TEST(YamlReaderTest, ReadsEveryKindOfValue) {
  const YamlMap root = Parse(
      "x: 1.5\n"
      "n: 0x10\n"
      "flag: true\n"
      "name: can0\n"
      "v: [1, 2, 3]\n"
      "w: [4, 5]\n"
      "pts: [[0, 1], [2, 3]]\n"
      "sub: {a: -2}\n"
      "items: [{k: 1}, {k: 2}]\n");
  EXPECT_EQ(root.GetDouble("x", {0.0, 2.0}), 1.5);
  EXPECT_EQ(root.GetInt("n", 0, 100), 16);
  EXPECT_TRUE(root.GetBool("flag"));
  EXPECT_EQ(root.GetString("name"), "can0");
  EXPECT_EQ((root.GetArray<3>("v", {})), (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(root.GetVector("w", 1, 4, {}), (std::vector<double>{4, 5}));
  const auto pts = root.GetArrayList<2>("pts", 1, 5, {});
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1][0], 2.0);
  EXPECT_EQ(root.GetMap("sub").GetInt("a", -5, 5), -2);
  const auto items = root.GetMapList("items", 1, 4);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].GetInt("k", 0, 9), 1);
  EXPECT_EQ(items[1].GetInt("k", 0, 9), 2);
  EXPECT_EQ(items[1].path(), "items[1]");
  EXPECT_NO_THROW(root.Finish());
}

TEST(YamlReaderTest, OptionalKeysTakeTheirDefaultWhenAbsent) {
  const YamlMap root = Parse("present: 3\n");
  EXPECT_EQ(root.GetDouble("absent", {0.0, 1.0}, 0.25), 0.25);
  EXPECT_EQ(root.GetInt("present", 0, 9, 7), 3);
  EXPECT_FALSE(root.GetBool("flag", false));
  EXPECT_FALSE(root.FindMap("sub").has_value());
  EXPECT_NO_THROW(root.Finish());
}

TEST(YamlReaderTest, MissingRequiredKeyNamesPathAndExpectation) {
  const YamlMap root = Parse("mpc:\n  horizon_s: 1.0\n");
  const YamlMap mpc = root.GetMap("mpc");
  EXPECT_EQ(
      ErrorOf([&] { mpc.GetDouble("dt_s", {.min = 0.0, .max = 0.1, .min_exclusive = true}); }),
      "t.yaml:1: mpc.dt_s: missing required key: got nothing, allowed a number in (0, 0.1]");
}

TEST(YamlReaderTest, StringWhereNumberExpectedIsWrongType) {
  const YamlMap root = Parse("a:\n  b: fast\n");
  EXPECT_EQ(ErrorOf([&] {
              root.GetMap("a").GetDouble("b", {0.0, 1.0});
            }),
            "t.yaml:2: a.b: wrong type: got fast, allowed a number in [0, 1]");
}

TEST(YamlReaderTest, QuotedNumberIsAString) {
  const YamlMap root = Parse("b: \"0.5\"\n");
  EXPECT_EQ(ErrorOf([&] {
              root.GetDouble("b", {0.0, 1.0});
            }),
            "t.yaml:1: b: wrong type: got \"0.5\", allowed a number in [0, 1]");
}

TEST(YamlReaderTest, MapWhereListExpectedIsWrongType) {
  const YamlMap root = Parse("v: {x: 1}\n");
  EXPECT_EQ(ErrorOf([&] { root.GetArray<3>("v", {}); }),
            "t.yaml:1: v: wrong type: got a map, allowed a list of exactly 3 numbers");
}

TEST(YamlReaderTest, ListWhereMapExpectedIsWrongType) {
  const YamlMap root = Parse("sub: [1, 2]\n");
  EXPECT_EQ(ErrorOf([&] { root.GetMap("sub"); }),
            "t.yaml:1: sub: wrong type: got a list of 2, allowed a map");
}

TEST(YamlReaderTest, NullIsRefusedEvenForOptionalKeys) {
  const YamlMap root = Parse("x:\n");
  EXPECT_EQ(ErrorOf([&] {
              root.GetDouble("x", {0.0, 1.0}, 0.5);
            }),
            "t.yaml:1: x: wrong type: got null, allowed a number in [0, 1]");
}

TEST(YamlReaderTest, NanAndInfinityAreRefused) {
  const YamlMap root = Parse("a: .nan\nb: -.inf\nc: nan\n");
  EXPECT_EQ(ErrorOf([&] { root.GetDouble("a", {}); }),
            "t.yaml:1: a: not finite: got .nan, allowed any finite number");
  EXPECT_EQ(ErrorOf([&] { root.GetDouble("b", {.min = 0.0}); }),
            "t.yaml:2: b: not finite: got -.inf, allowed a number in >= 0");
  EXPECT_EQ(ErrorOf([&] { root.GetDouble("c", {}); }),
            "t.yaml:3: c: not finite: got nan, allowed any finite number");
}

TEST(YamlReaderTest, OutOfRangeNamesValueAndRange) {
  const YamlMap root = Parse("friction:\n  mu: 2.5\n");
  EXPECT_EQ(
      ErrorOf([&] {
        root.GetMap("friction").GetDouble("mu", {.min = 0.0, .max = 2.0, .min_exclusive = true});
      }),
      "t.yaml:2: friction.mu: out of range: got 2.5, allowed (0, 2]");
}

TEST(YamlReaderTest, ExclusiveBoundRefusesTheBoundItself) {
  const YamlMap root = Parse("mu: 0\n");
  EXPECT_EQ(ErrorOf([&] { root.GetDouble("mu", {.min = 0.0, .min_exclusive = true}); }),
            "t.yaml:1: mu: out of range: got 0, allowed > 0");
}

TEST(YamlReaderTest, ArrayElementOutOfRangeNamesItsIndex) {
  const YamlMap root = Parse("kp: [100, -1, 100]\n");
  EXPECT_EQ(ErrorOf([&] {
              root.GetArray<3>("kp", {0.0, 1e4});
            }),
            "t.yaml:1: kp[1]: out of range: got -1, allowed [0, 10000]");
}

TEST(YamlReaderTest, ArrayOfWrongLengthIsRefused) {
  const YamlMap root = Parse("kp: [1, 2]\n");
  EXPECT_EQ(ErrorOf([&] { root.GetArray<3>("kp", {}); }),
            "t.yaml:1: kp: wrong length: got a list of 2, allowed a list of exactly 3 numbers");
}

TEST(YamlReaderTest, IntegerRefusesFractionAndRange) {
  const YamlMap root = Parse("a: 1.5\nb: 0x800\n");
  EXPECT_EQ(ErrorOf([&] { root.GetInt("a", 0, 10); }),
            "t.yaml:1: a: wrong type: got 1.5, allowed an integer in [0, 10]");
  EXPECT_EQ(ErrorOf([&] { root.GetInt("b", 1, 0x7FF); }),
            "t.yaml:2: b: out of range: got 0x800, allowed [1, 2047]");
}

TEST(YamlReaderTest, BoolAcceptsOnlyTrueAndFalse) {
  const YamlMap root = Parse("a: yes\n");
  EXPECT_EQ(ErrorOf([&] { root.GetBool("a"); }),
            "t.yaml:1: a: wrong type: got yes, allowed true or false");
}

TEST(YamlReaderTest, StringOutsideAllowedSetIsRefused) {
  const YamlMap root = Parse("gait: gallop\n");
  EXPECT_EQ(ErrorOf([&] {
              root.GetString("gait", {"crawl", "trot"});
            }),
            "t.yaml:1: gait: not an allowed choice: got gallop, allowed one of {crawl, trot}");
}

TEST(YamlReaderTest, EnumMapsChoiceToValue) {
  enum class Gait { kCrawl, kTrot };
  const YamlMap root = Parse("gait: trot\n");
  EXPECT_EQ(root.GetEnum<Gait>("gait", {{"crawl", Gait::kCrawl}, {"trot", Gait::kTrot}}),
            Gait::kTrot);
}

TEST(YamlReaderTest, UnknownTopLevelKeyListsTheKnownOnes) {
  const YamlMap root = Parse("a: 1\nbogus: 2\n");
  root.GetInt("a", 0, 9);
  root.GetInt("b", 0, 9, 0);
  EXPECT_EQ(ErrorOf([&] { root.Finish(); }),
            "t.yaml:2: bogus: unknown key: got bogus, allowed one of {a, b}");
}

TEST(YamlReaderTest, UnknownNestedKeyIsFoundFromTheRoot) {
  const YamlMap root = Parse("mpc:\n  friction_cone:\n    mu: 1\n    muu: 2\n");
  root.GetMap("mpc").GetMap("friction_cone").GetDouble("mu", {});
  EXPECT_EQ(ErrorOf([&] { root.Finish(); }),
            "t.yaml:4: mpc.friction_cone.muu: unknown key: got muu, allowed one of {mu}");
}

TEST(YamlReaderTest, UnknownKeyInListElementNamesTheIndex) {
  const YamlMap root = Parse("items:\n  - {k: 1}\n  - {k: 2, extra: 3}\n");
  for (const YamlMap& item : root.GetMapList("items", 2, 2)) item.GetInt("k", 0, 9);
  EXPECT_EQ(ErrorOf([&] { root.Finish(); }),
            "t.yaml:3: items[1].extra: unknown key: got extra, allowed one of {k}");
}

TEST(YamlReaderTest, UnreadSectionIsUnknown) {
  const YamlMap root = Parse("a: 1\nextra:\n  b: 2\n");
  root.GetInt("a", 0, 9);
  EXPECT_EQ(ErrorOf([&] { root.Finish(); }),
            "t.yaml:2: extra: unknown key: got extra, allowed one of {a}");
}

TEST(YamlReaderTest, DuplicateKeyIsRefused) {
  const YamlMap root = Parse("a: 1\na: 2\n");
  root.GetInt("a", 0, 9);
  EXPECT_EQ(ErrorOf([&] { root.Finish(); }),
            "t.yaml:2: a: duplicate key: got a, allowed each key once per map");
}

TEST(YamlReaderTest, FailNamesTheKeyAndItsLine) {
  const YamlMap root = Parse("lower: 1\nupper: 0\n");
  EXPECT_EQ(ErrorOf([&] { root.Fail("upper", "not above lower", "0", "> 1"); }),
            "t.yaml:2: upper: not above lower: got 0, allowed > 1");
}

TEST(YamlReaderTest, SyntaxErrorNamesLineAndText) {
  const std::string message = ErrorOf([] { Parse("a: 1\nb: [1, 2\nc: 3\n"); });
  EXPECT_EQ(message.rfind("t.yaml:3: YAML syntax error (", 0), 0u) << message;
  EXPECT_NE(message.find("got 'c: 3', allowed valid YAML"), std::string::npos) << message;
}

TEST(YamlReaderTest, BadIndentationNamesLine) {
  const std::string message = ErrorOf([] { Parse("a: 1\n  b: 2\n"); });
  EXPECT_EQ(message.rfind("t.yaml:2: YAML syntax error (illegal map value)", 0), 0u) << message;
}

TEST(YamlReaderTest, EmptyDocumentIsRefused) {
  EXPECT_EQ(ErrorOf([] { Parse(""); }),
            "t.yaml: top level is not a map: got an empty document, allowed a map of keys");
}

class YamlFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("surefoot_yaml_reader_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(YamlFileTest, MissingFileNamesThePath) {
  const auto path = dir_ / "nope.yaml";
  EXPECT_EQ(ErrorOf([&] { LoadYamlFile(path); }),
            path.string() +
                ": cannot open file: got a missing file, allowed an existing, "
                "readable YAML file");
}

TEST_F(YamlFileTest, DirectoryIsNotAFile) {
  EXPECT_EQ(ErrorOf([&] { LoadYamlFile(dir_); }),
            dir_.string() +
                ": cannot open file: got not a regular file, allowed an existing, "
                "readable YAML file");
}

TEST_F(YamlFileTest, LoadedFileKnowsItsNameAndFolder) {
  const auto path = dir_ / "ok.yaml";
  std::ofstream(path) << "x: 2\n";
  const YamlMap root = LoadYamlFile(path);
  EXPECT_EQ(root.folder(), dir_);
  EXPECT_EQ(ErrorOf([&] {
              root.GetDouble("x", {0.0, 1.0});
            }),
            path.string() + ":1: x: out of range: got 2, allowed [0, 1]");
}

// Exactly one document: a second one after "---" would be silently ignored otherwise.
TEST(YamlReaderTest, RefusesASecondDocument) {
  EXPECT_EQ(ErrorOf([] { Parse("x: 1\n---\nx: 2\n"); }),
            "t.yaml:2: a second YAML document: got '---', allowed exactly one document per file");
}

TEST(YamlReaderTest, ASecondDocumentAfterAnEndMarkerIsRefusedToo) {
  EXPECT_EQ(ErrorOf([] { Parse("x: 1\n...\nx: 2\n"); }),
            "t.yaml:3: a second YAML document: got 'x: 2', allowed exactly one document per file");
}

TEST(YamlReaderTest, OneDocumentWithAnExplicitStartAndEndLoads) {
  EXPECT_EQ(ErrorOf([] { Parse("# comment\n---\nx: 1\n...\n"); }), "");
}

// yaml-cpp's LoadAll, which would count the documents, never returns on this one.
TEST(YamlReaderTest, AnInputThatHangsYamlCppsLoadAllIsAnswered) {
  EXPECT_NE(ErrorOf([] { Parse(", Fla"); }), "");
}

// yaml-cpp recurses once per level of nesting: 100 000 levels would exhaust the stack.
TEST(YamlReaderTest, RefusesFlowCollectionsNestedTooDeep) {
  const std::string deep = "x: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_EQ(ErrorOf([&] { Parse(deep); }),
            "t.yaml:1: nested too deep: got 65 levels of [ or {, allowed at most 64");
}

TEST(YamlReaderTest, RefusesAFileTooLarge) {
  const std::string huge = "x: \"" + std::string(5u << 20, 'a') + "\"\n";
  EXPECT_EQ(ErrorOf([&] { Parse(huge); }),
            "t.yaml: file too large: got 5242886 bytes, allowed at most 4194304 bytes");
}

}  // namespace
}  // namespace surefoot::config
