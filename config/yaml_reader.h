#pragma once
/// @file
/// A small validating reader over yaml-cpp for every file that crosses a boundary (robot and
/// controller configuration, scenario files). Each value is read with its type and allowed range;
/// anything else is refused with a ConfigError that names the file, the line, the key path, the
/// value found and what is allowed:
///
///     controller.yaml:53: mpc.friction_cone.mu: out of range: got 0, allowed (0, 10000]
///
/// Typical use:
///
///     YamlMap root = LoadYamlFile(path);
///     YamlMap mpc = root.GetMap("mpc");
///     double dt = mpc.GetDouble("dt_s", {.min = 0.0, .max = 0.1, .min_exclusive = true});
///     int iterations = mpc.GetInt("sqp_iterations", 1, 10, /*default_value=*/1);
///     root.Finish();  // refuses every key (anywhere in the file) that nobody read
///
/// Not real-time: reading allocates and throws. Use it at start-up or when a file is loaded.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace surefoot::config {

/// Bad user data in a YAML file (or a missing or unparsable file). A value.
/// what() is always "<file>[:<line>]: [<key.path>: ]<problem>: got <value>, allowed <allowed>";
/// the line (1-based) is left out when unknown, the key path when the problem concerns the whole
/// file (missing file, YAML syntax error).
class ConfigError : public std::runtime_error {
 public:
  /// @param line 1-based line in `file`, or 0 when unknown.
  ConfigError(std::string file, int line, std::string key_path, std::string problem,
              std::string value, std::string allowed);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string file_;
  int line_;
  std::string key_path_;
  std::string problem_;
  std::string value_;
  std::string allowed_;
};

/// An allowed interval of real numbers; bounds inclusive unless marked exclusive. A value.
/// `{0.0, 2.0}` is [0, 2]; `{.min = 0.0, .max = 2.0, .min_exclusive = true}` is (0, 2].
/// Non-finite values (NaN, inf) are always refused, whatever the bounds.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  bool Contains(double x) const;
  /// "[0, 2]", "(0, 2]", "> 0", "<= 5", "any finite number".
  std::string ToString() const;
};

/// Concatenates strings, string views and C strings, e.g. for ConfigError messages. (Also avoids
/// GCC 12's false -Wrestrict warning on `"literal" + std::string&&`.)
template <typename... Parts>
std::string StrCat(const Parts&... parts) {
  std::string out;
  ((out += parts), ...);
  return out;
}

/// The shortest text that reads back as the same double ("0.015", "1e-09", "250"), for messages.
std::string FormatNumber(double x);

namespace internal {
struct Document;  // the parsed file and the record of which keys were read
}  // namespace internal

/// One YAML mapping of a file, with its key path (e.g. "mpc.friction_cone"; "" for the root,
/// "joints[3]" for an element of a list). A value: copies refer to the same parsed document and
/// share its record of which keys were read.
///
/// Every getter records its key as known (present or not) and, if present, as read, so that
/// Finish() can refuse the keys that no getter read and list the known ones in its message.
/// Not thread-safe (copies share the record).
/// Required getters throw ConfigError if the key is missing; optional ones (with a
/// `default_value`) return the default when the key is absent, but an explicit null
/// (`key:` or `key: ~`) is refused like any other wrong type. Defaults are not range-checked.
/// Numbers must be plain (unquoted) YAML scalars; "1.5" in quotes is a string, not a number.
/// Every getter throws ConfigError on a missing required key, a wrong type, a value out of its
/// range or set, a non-finite number, or a list of the wrong length.
class YamlMap {
 public:
  /// Real number in `range` (finite).
  double GetDouble(std::string_view key, Range range) const;
  double GetDouble(std::string_view key, Range range, double default_value) const;

  /// Integer in [min, max]; decimal, or hexadecimal with a 0x prefix (CAN ids). "1.0" is refused.
  int GetInt(std::string_view key, int min, int max) const;
  int GetInt(std::string_view key, int min, int max, int default_value) const;

  /// `true` or `false` (YAML 1.2 spelling only: yes/no/on/off are refused as ambiguous).
  bool GetBool(std::string_view key) const;
  bool GetBool(std::string_view key, bool default_value) const;

  /// Non-empty string scalar (quoted or not; a plain number such as 12 is read as "12").
  std::string GetString(std::string_view key) const;
  std::string GetString(std::string_view key, std::string default_value) const;
  /// String that must be one of `allowed`.
  std::string GetString(std::string_view key,
                        std::initializer_list<std::string_view> allowed) const;

  /// A string from a fixed set mapped to an enum (or any value type), e.g.
  /// `GetEnum<Gait>("gait", {{"crawl", Gait::kCrawl}, {"trot", Gait::kTrot}})`.
  template <typename E>
  E GetEnum(std::string_view key,
            std::initializer_list<std::pair<std::string_view, E>> choices) const;
  template <typename E>
  E GetEnum(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> choices,
            E default_value) const;

  /// A list of exactly N numbers, each in `range`.
  template <std::size_t N>
  std::array<double, N> GetArray(std::string_view key, Range range) const;
  template <std::size_t N>
  std::array<double, N> GetArray(std::string_view key, Range range,
                                 const std::array<double, N>& default_value) const;

  /// A list of min_size..max_size non-empty strings, each one of `allowed` (any string when
  /// `allowed` is empty), e.g. `variants: [baseline, probe-blind]`.
  std::vector<std::string> GetStringList(std::string_view key, std::size_t min_size,
                                         std::size_t max_size,
                                         std::initializer_list<std::string_view> allowed = {}) const;

  /// A list of min_size..max_size numbers, each in `range`.
  std::vector<double> GetVector(std::string_view key, std::size_t min_size, std::size_t max_size,
                                Range range) const;

  /// A list of min_size..max_size lists of exactly N numbers each, e.g. points `[[0, 0], [1, 0]]`.
  template <std::size_t N>
  std::vector<std::array<double, N>> GetArrayList(std::string_view key, std::size_t min_size,
                                                  std::size_t max_size, Range range) const;

  /// A nested mapping (required).
  YamlMap GetMap(std::string_view key) const;
  /// A nested mapping if the key is present; an empty optional if it is absent.
  std::optional<YamlMap> FindMap(std::string_view key) const;
  /// A list of min_size..max_size mappings; element i has key path "<key>[i]".
  std::vector<YamlMap> GetMapList(std::string_view key, std::size_t min_size,
                                  std::size_t max_size) const;

  /// Whether the key is present (marks it as asked for, not as read).
  bool Has(std::string_view key) const;

  /// Refuses, with the first offender, every key in this mapping and in every mapping below it
  /// that no getter read (listing the keys that were asked for), and every duplicated key.
  /// Call once on the root after reading a file.
  void Finish() const;

  /// Throws a ConfigError about `key` of this mapping (for checks across fields, e.g. lower <
  /// upper). `key` may index into a list ("stance[1][2]"). The line is the key's if present, else
  /// that of this mapping's own key (none for the root). `value` and `allowed` are written as
  /// given.
  [[noreturn]] void Fail(std::string_view key, std::string_view problem, std::string_view value,
                         std::string_view allowed) const;

  /// The key path of `key` in this mapping, e.g. "mpc.friction_cone.mu".
  std::string KeyPath(std::string_view key) const;
  /// This mapping's own key path ("" for the root).
  const std::string& path() const { return path_; }
  /// The file name used in messages (as given to LoadYamlFile / ParseYaml).
  const std::string& file() const;
  /// The folder of the file (for resolving relative paths); empty for ParseYaml.
  std::filesystem::path folder() const;

 private:
  friend YamlMap ParseYaml(std::string_view text, std::string source_name,
                           std::filesystem::path folder);

  struct Found {  // a key looked up in this mapping
    YAML::Node value;
    int line;  // 1-based line of the key, 0 if unknown
  };

  YamlMap(std::shared_ptr<internal::Document> doc, YAML::Node node, std::string path, int line);

  std::optional<Found> Lookup(std::string_view key) const;
  Found Require(std::string_view key, std::string_view what_expected) const;
  YamlMap AsMap(const YAML::Node& node, std::string path, int line) const;
  double ToDouble(const YAML::Node& node, const std::string& path, int line, Range range) const;
  std::string ToString(const YAML::Node& node, const std::string& path, int line) const;
  YAML::Node ToList(const YAML::Node& node, const std::string& path, int line, std::size_t min_size,
                    std::size_t max_size, std::string_view element) const;
  [[noreturn]] void Throw(const std::string& path, int line, std::string_view problem,
                          std::string_view value, std::string_view allowed) const;
  void CheckUnknownKeys(const YAML::Node& node, const std::string& path) const;
  static std::string Describe(const YAML::Node& node);

  std::shared_ptr<internal::Document> doc_;
  YAML::Node node_;
  std::string path_;
  int line_;  // 1-based line of this mapping's key (or list element), 0 for the root
};

/// Reads and parses a YAML file whose top level is a mapping. The file name in messages is
/// `file` as given. Throws ConfigError if the file is missing or unreadable (naming the path),
/// if it is not valid YAML (with the parser's line), or if its top level is not a mapping.
YamlMap LoadYamlFile(const std::filesystem::path& file);

/// Parses YAML text (e.g. from a command or a test) whose top level is a mapping; `source_name`
/// stands for the file in messages and `folder` is what folder() returns. Throws like
/// LoadYamlFile.
YamlMap ParseYaml(std::string_view text, std::string source_name,
                  std::filesystem::path folder = {});

// ---- templates ----

template <typename E>
E YamlMap::GetEnum(std::string_view key,
                   std::initializer_list<std::pair<std::string_view, E>> choices) const {
  std::vector<std::string_view> names;
  for (const auto& [name, value] : choices) names.push_back(name);
  const Found found = Require(key, "a string");
  const std::string text = ToString(found.value, KeyPath(key), found.line);
  for (const auto& [name, value] : choices) {
    if (text == name) return value;
  }
  std::string allowed = "one of {";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) allowed += ", ";
    allowed += names[i];
  }
  Throw(KeyPath(key), found.line, "not an allowed choice", text, allowed + "}");
}

template <typename E>
E YamlMap::GetEnum(std::string_view key,
                   std::initializer_list<std::pair<std::string_view, E>> choices,
                   E default_value) const {
  if (!Has(key)) return default_value;
  return GetEnum<E>(key, choices);
}

template <std::size_t N>
std::array<double, N> YamlMap::GetArray(std::string_view key, Range range) const {
  const Found found = Require(key, "a list of numbers");
  const std::string path = KeyPath(key);
  const YAML::Node list = ToList(found.value, path, found.line, N, N, "numbers");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = ToDouble(list[i], path + "[" + std::to_string(i) + "]", found.line, range);
  }
  return out;
}

template <std::size_t N>
std::array<double, N> YamlMap::GetArray(std::string_view key, Range range,
                                        const std::array<double, N>& default_value) const {
  if (!Has(key)) return default_value;
  return GetArray<N>(key, range);
}

template <std::size_t N>
std::vector<std::array<double, N>> YamlMap::GetArrayList(std::string_view key, std::size_t min_size,
                                                         std::size_t max_size, Range range) const {
  const Found found = Require(key, "a list of lists of numbers");
  const std::string path = KeyPath(key);
  const YAML::Node list = ToList(found.value, path, found.line, min_size, max_size,
                                 std::string("lists of ") + std::to_string(N) + " numbers");
  std::vector<std::array<double, N>> out(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string element_path = path + "[" + std::to_string(i) + "]";
    const YAML::Node inner = ToList(list[i], element_path, found.line, N, N, "numbers");
    for (std::size_t j = 0; j < N; ++j) {
      out[i][j] =
          ToDouble(inner[j], element_path + "[" + std::to_string(j) + "]", found.line, range);
    }
  }
  return out;
}

}  // namespace surefoot::config
