#include "config/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

namespace surefoot::config {

namespace internal {
struct Document {
  std::string file;
  std::filesystem::path folder;
  std::string text;            // the source, to quote the line of a syntax error
  std::set<std::string> read;  // key paths that a getter read
  std::map<std::string, std::vector<std::string>> asked;  // map path -> keys asked for, in order
};
}  // namespace internal

namespace {

std::string FormatMessage(const std::string& file, int line, const std::string& key_path,
                          const std::string& problem, const std::string& value,
                          const std::string& allowed) {
  std::string out = file;
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
  }
  out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  out += problem + ": got " + value + ", allowed " + allowed;
  return out;
}

// yaml-cpp gives null nodes no reliable mark; their key's line stands in.
int LineOf(const YAML::Node& node, int fallback) {
  if (node.IsNull()) return fallback;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

bool IsPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

// YAML 1.2 spellings of NaN and infinity (core schema), which from_chars does not know.
bool IsYamlNonFinite(std::string_view text) {
  for (std::string_view word : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "+.inf", "+.Inf",
                                "+.INF", "-.inf", "-.Inf", "-.INF"}) {
    if (text == word) return true;
  }
  return false;
}

std::optional<double> ParseDouble(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> ParseInt(std::string_view text) {
  bool negative = false;
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    base = 16;
    text.remove_prefix(2);
  }
  if (text.empty() || text.front() == '-' || text.front() == '+') return std::nullopt;
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return negative ? -value : value;
}

std::string LineText(const std::string& text, int line0) {
  std::istringstream in(text);
  std::string line;
  for (int i = 0; i <= line0; ++i) {
    if (!std::getline(in, line)) return "end of file";
  }
  const auto first = line.find_first_not_of(" \t");
  if (first == std::string::npos) return "an empty line";
  return std::string("'") + line.substr(first) + "'";
}

std::string ListOf(const std::vector<std::string>& names) {
  if (names.empty()) return "no keys here";
  std::string out = "one of {";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : ", ") + names[i];
  return out + "}";
}

std::string SizeRange(std::size_t min_size, std::size_t max_size, std::string_view element) {
  const std::string count = min_size == max_size
                                ? std::string("exactly ") + std::to_string(min_size)
                                : std::to_string(min_size) + ".." + std::to_string(max_size);
  return count + " " + std::string(element);
}

}  // namespace

std::string FormatNumber(double x) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

// ---- ConfigError ----

ConfigError::ConfigError(std::string file, int line, std::string key_path, std::string problem,
                         std::string value, std::string allowed)
    : std::runtime_error(FormatMessage(file, line, key_path, problem, value, allowed)),
      file_(std::move(file)),
      line_(line),
      key_path_(std::move(key_path)),
      problem_(std::move(problem)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

// ---- Range ----

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above_min = min_exclusive ? x > min : x >= min;
  const bool below_max = max_exclusive ? x < max : x <= max;
  return above_min && below_max;
}

std::string Range::ToString() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string(min_exclusive ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) +
           (max_exclusive ? ")" : "]");
  }
  if (has_min) return std::string(min_exclusive ? "> " : ">= ") + FormatNumber(min);
  if (has_max) return std::string(max_exclusive ? "< " : "<= ") + FormatNumber(max);
  return "any finite number";
}

namespace {
std::string NumberIn(const Range& range) {
  const std::string text = range.ToString();
  return text == "any finite number" ? text : StrCat("a number in ", text);
}
}  // namespace

// ---- YamlMap ----

YamlMap::YamlMap(std::shared_ptr<internal::Document> doc, YAML::Node node, std::string path,
                 int line)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)), line_(line) {}

const std::string& YamlMap::file() const { return doc_->file; }

std::filesystem::path YamlMap::folder() const { return doc_->folder; }

std::string YamlMap::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void YamlMap::Throw(const std::string& path, int line, std::string_view problem,
                    std::string_view value, std::string_view allowed) const {
  throw ConfigError(doc_->file, line, path, std::string(problem), std::string(value),
                    std::string(allowed));
}

void YamlMap::Fail(std::string_view key, std::string_view problem, std::string_view value,
                   std::string_view allowed) const {
  const std::optional<Found> found = Lookup(key.substr(0, key.find('[')));
  Throw(KeyPath(key), found ? found->line : line_, problem, value, allowed);
}

std::string YamlMap::Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      if (node.Scalar().empty()) return "''";
      return node.Tag() == "?" ? node.Scalar() : "\"" + node.Scalar() + "\"";
    case YAML::NodeType::Sequence:
      return std::string("a list of ") + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
  }
  return "an unknown node";
}

std::optional<YamlMap::Found> YamlMap::Lookup(std::string_view key) const {
  std::vector<std::string>& asked = doc_->asked[path_];
  if (std::find(asked.begin(), asked.end(), key) == asked.end()) asked.emplace_back(key);
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      return Found{it->second, LineOf(it->first, line_)};
    }
  }
  return std::nullopt;
}

bool YamlMap::Has(std::string_view key) const { return Lookup(key).has_value(); }

YamlMap::Found YamlMap::Require(std::string_view key, std::string_view what_expected) const {
  std::optional<Found> found = Lookup(key);
  if (!found) Throw(KeyPath(key), line_, "missing required key", "nothing", what_expected);
  doc_->read.insert(KeyPath(key));
  return *found;
}

double YamlMap::ToDouble(const YAML::Node& node, const std::string& path, int line,
                         Range range) const {
  line = LineOf(node, line);
  const std::string allowed = NumberIn(range);
  if (!IsPlainScalar(node)) Throw(path, line, "wrong type", Describe(node), allowed);
  const std::string& text = node.Scalar();
  if (IsYamlNonFinite(text)) Throw(path, line, "not finite", text, allowed);
  const std::optional<double> value = ParseDouble(text);
  if (!value) Throw(path, line, "wrong type", Describe(node), allowed);
  if (!std::isfinite(*value)) Throw(path, line, "not finite", text, allowed);
  if (!range.Contains(*value)) Throw(path, line, "out of range", text, range.ToString());
  return *value;
}

std::string YamlMap::ToString(const YAML::Node& node, const std::string& path, int line) const {
  line = LineOf(node, line);
  if (!node.IsScalar()) Throw(path, line, "wrong type", Describe(node), "a string");
  if (node.Scalar().empty()) Throw(path, line, "empty string", "''", "a non-empty string");
  return node.Scalar();
}

YAML::Node YamlMap::ToList(const YAML::Node& node, const std::string& path, int line,
                           std::size_t min_size, std::size_t max_size,
                           std::string_view element) const {
  line = LineOf(node, line);
  const std::string allowed = std::string("a list of ") + SizeRange(min_size, max_size, element);
  if (!node.IsSequence()) Throw(path, line, "wrong type", Describe(node), allowed);
  if (node.size() < min_size || node.size() > max_size) {
    Throw(path, line, "wrong length", Describe(node), allowed);
  }
  return node;
}

YamlMap YamlMap::AsMap(const YAML::Node& node, std::string path, int line) const {
  if (!node.IsMap()) Throw(path, line, "wrong type", Describe(node), "a map");
  return YamlMap(doc_, node, std::move(path), line);
}

double YamlMap::GetDouble(std::string_view key, Range range) const {
  const Found found = Require(key, NumberIn(range));
  return ToDouble(found.value, KeyPath(key), found.line, range);
}

double YamlMap::GetDouble(std::string_view key, Range range, double default_value) const {
  if (!Has(key)) return default_value;
  return GetDouble(key, range);
}

int YamlMap::GetInt(std::string_view key, int min, int max) const {
  const std::string range =
      std::string("[") + std::to_string(min) + ", " + std::to_string(max) + "]";
  const Found found = Require(key, "an integer in " + range);
  const std::string path = KeyPath(key);
  const int line = LineOf(found.value, found.line);
  if (!IsPlainScalar(found.value)) {
    Throw(path, line, "wrong type", Describe(found.value), "an integer in " + range);
  }
  const std::string& text = found.value.Scalar();
  const std::optional<std::int64_t> value = ParseInt(text);
  if (!value) Throw(path, line, "wrong type", Describe(found.value), "an integer in " + range);
  if (*value < min || *value > max) Throw(path, line, "out of range", text, range);
  return static_cast<int>(*value);
}

int YamlMap::GetInt(std::string_view key, int min, int max, int default_value) const {
  if (!Has(key)) return default_value;
  return GetInt(key, min, max);
}

bool YamlMap::GetBool(std::string_view key) const {
  const Found found = Require(key, "true or false");
  const int line = LineOf(found.value, found.line);
  if (IsPlainScalar(found.value)) {
    if (found.value.Scalar() == "true") return true;
    if (found.value.Scalar() == "false") return false;
  }
  Throw(KeyPath(key), line, "wrong type", Describe(found.value), "true or false");
}

bool YamlMap::GetBool(std::string_view key, bool default_value) const {
  if (!Has(key)) return default_value;
  return GetBool(key);
}

std::string YamlMap::GetString(std::string_view key) const {
  const Found found = Require(key, "a string");
  return ToString(found.value, KeyPath(key), found.line);
}

std::string YamlMap::GetString(std::string_view key, std::string default_value) const {
  if (!Has(key)) return default_value;
  return GetString(key);
}

std::string YamlMap::GetString(std::string_view key,
                               std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> names(allowed.begin(), allowed.end());
  const Found found = Require(key, ListOf(names));
  std::string text = ToString(found.value, KeyPath(key), found.line);
  if (std::find(names.begin(), names.end(), text) == names.end()) {
    Throw(KeyPath(key), LineOf(found.value, found.line), "not an allowed choice", text,
          ListOf(names));
  }
  return text;
}

std::vector<double> YamlMap::GetVector(std::string_view key, std::size_t min_size,
                                       std::size_t max_size, Range range) const {
  const Found found = Require(key, "a list of numbers");
  const std::string path = KeyPath(key);
  const YAML::Node list = ToList(found.value, path, found.line, min_size, max_size, "numbers");
  std::vector<double> out(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    out[i] = ToDouble(list[i], path + "[" + std::to_string(i) + "]", found.line, range);
  }
  return out;
}

std::vector<std::string> YamlMap::GetStringList(
    std::string_view key, std::size_t min_size, std::size_t max_size,
    std::initializer_list<std::string_view> allowed) const {
  const std::vector<std::string> names(allowed.begin(), allowed.end());
  const Found found = Require(key, "a list of strings");
  const std::string path = KeyPath(key);
  const YAML::Node list = ToList(found.value, path, found.line, min_size, max_size, "strings");
  std::vector<std::string> out(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string element = path + "[" + std::to_string(i) + "]";
    out[i] = ToString(list[i], element, found.line);
    if (!names.empty() && std::find(names.begin(), names.end(), out[i]) == names.end()) {
      Throw(element, LineOf(list[i], found.line), "not an allowed choice", out[i], ListOf(names));
    }
  }
  return out;
}

YamlMap YamlMap::GetMap(std::string_view key) const {
  const Found found = Require(key, "a map");
  return AsMap(found.value, KeyPath(key), found.line);
}

std::optional<YamlMap> YamlMap::FindMap(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return GetMap(key);
}

std::vector<YamlMap> YamlMap::GetMapList(std::string_view key, std::size_t min_size,
                                         std::size_t max_size) const {
  const Found found = Require(key, "a list of maps");
  const std::string path = KeyPath(key);
  const YAML::Node list = ToList(found.value, path, found.line, min_size, max_size, "maps");
  std::vector<YamlMap> out;
  out.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(
        AsMap(list[i], path + "[" + std::to_string(i) + "]", LineOf(list[i], found.line)));
  }
  return out;
}

void YamlMap::CheckUnknownKeys(const YAML::Node& node, const std::string& path) const {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckUnknownKeys(node[i], path + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const int line = LineOf(it->first, 0);
    if (!it->first.IsScalar()) {
      Throw(path, line, "key is not a string", Describe(it->first), "a string key");
    }
    const std::string& key = it->first.Scalar();
    const std::string child_path = path.empty() ? key : path + "." + key;
    if (!seen.insert(key).second) {
      Throw(child_path, line, "duplicate key", key, "each key once per map");
    }
    if (doc_->read.count(child_path) == 0) {
      const auto asked = doc_->asked.find(path);
      Throw(child_path, line, "unknown key", key,
            ListOf(asked == doc_->asked.end() ? std::vector<std::string>{} : asked->second));
    }
    CheckUnknownKeys(it->second, child_path);
  }
}

void YamlMap::Finish() const { CheckUnknownKeys(node_, path_); }

// ---- loading ----

namespace {

// Bounds of a configuration file: far above any of the project's, far below what exhausts
// yaml-cpp's recursive parser.
constexpr std::size_t kMaxYamlBytes = 4u << 20;
constexpr int kMaxYamlNesting = 64;

// What yaml-cpp is not asked to judge, checked on the text first:
//  - exactly one document: YAML::Load silently ignores a second one after "---", and
//    YAML::LoadAll, which would count them, loops forever on some malformed inputs (", x" with
//    yaml-cpp 0.7). A document marker ("---", or "..." then more content) at the start of a line
//    after the first document's content is a second document (the YAML spec forbids those
//    markers inside scalars, and block scalars of a top-level map are indented);
//  - flow collections ([ { ) nested deeper than kMaxYamlNesting, or block indentation deeper than
//    that many levels (yaml-cpp recurses once per level).
void CheckYamlNesting(const internal::Document& doc) {
  {
    bool content = false;  // the first document's content has begun
    bool ended = false;    // "..." closed it
    int line_number = 0;
    std::size_t start = 0;
    while (start <= doc.text.size()) {
      const std::size_t end = std::min(doc.text.find('\n', start), doc.text.size());
      const std::string_view line(doc.text.data() + start, end - start);
      ++line_number;
      auto marker = [&line](std::string_view m) {
        return line.substr(0, 3) == m &&
               (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
      };
      const std::size_t first = line.find_first_not_of(" \t\r");
      const bool blank = first == std::string_view::npos || line[first] == '#';
      if (marker("---")) {
        if (content || ended) {
          throw ConfigError(doc.file, line_number, "", "a second YAML document",
                            LineText(doc.text, line_number - 1), "exactly one document per file");
        }
        content = line.find_first_not_of(" \t\r", 3) != std::string_view::npos &&
                  line[line.find_first_not_of(" \t\r", 3)] != '#';
      } else if (marker("...")) {
        ended = true;
      } else if (!blank && !(line[0] == '%' && !content)) {
        if (ended) {
          throw ConfigError(doc.file, line_number, "", "a second YAML document",
                            LineText(doc.text, line_number - 1), "exactly one document per file");
        }
        content = true;
      }
      start = end + 1;
    }
  }
  int flow = 0;
  int line = 1;
  bool in_comment = false;
  char quote = 0;
  bool line_start = true;
  int indent = 0;
  for (const char c : doc.text) {
    if (c == '\n') {
      ++line;
      in_comment = false;
      line_start = true;
      indent = 0;
      if (quote == '\'') quote = 0;  // a single-quoted scalar does not span lines here
      continue;
    }
    if (line_start) {
      if (c == ' ') {
        if (++indent > 2 * kMaxYamlNesting * 4) {
          throw ConfigError(doc.file, line, "", "indented too deep", std::to_string(indent) +
                            " spaces", "at most " + std::to_string(2 * kMaxYamlNesting * 4));
        }
        continue;
      }
      line_start = false;
    }
    if (in_comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') {
      in_comment = true;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++flow > kMaxYamlNesting) {
        throw ConfigError(doc.file, line, "", "nested too deep",
                          std::to_string(flow) + " levels of [ or {",
                          "at most " + std::to_string(kMaxYamlNesting));
      }
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
  }
}

}  // namespace

YamlMap ParseYaml(std::string_view text, std::string source_name, std::filesystem::path folder) {
  auto doc = std::make_shared<internal::Document>();
  doc->file = std::move(source_name);
  doc->folder = std::move(folder);
  doc->text = std::string(text);
  if (doc->text.size() > kMaxYamlBytes) {
    throw ConfigError(doc->file, 0, "", "file too large", std::to_string(doc->text.size()) + " bytes",
                      "at most " + std::to_string(kMaxYamlBytes) + " bytes");
  }
  CheckYamlNesting(*doc);
  YAML::Node root;
  try {
    root = YAML::Load(doc->text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(
        doc->file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error (" + e.msg + ")",
        e.mark.line >= 0 ? LineText(doc->text, e.mark.line) : "unknown text", "valid YAML");
  }
  if (!root.IsMap()) {
    throw ConfigError(doc->file, LineOf(root, 0), "", "top level is not a map",
                      root.IsNull() ? "an empty document" : YamlMap::Describe(root),
                      "a map of keys");
  }
  return YamlMap(doc, root, "", 0);
}

YamlMap LoadYamlFile(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) {
    throw ConfigError(file.string(), 0, "", "cannot open file", "a missing file",
                      "an existing, readable YAML file");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(file.string(), 0, "", "cannot open file", "not a regular file",
                      "an existing, readable YAML file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in.is_open()) {
    throw ConfigError(file.string(), 0, "", "cannot open file", std::strerror(errno),
                      "an existing, readable YAML file");
  }
  std::ostringstream content;
  content << in.rdbuf();
  return ParseYaml(content.str(), file.string(), file.parent_path());
}

}  // namespace surefoot::config
