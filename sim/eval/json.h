#pragma once
/// @file
/// Writing and reading the small JSON files of runs and suites (metrics.json, terrain.json,
/// summary.json). Writing: text helpers that give the same bytes for the same values (numbers
/// with std::to_chars, locale-independent; non-finite numbers as null). Reading: JSON is YAML's
/// flow style, so yaml-cpp (already a dependency) parses it; ReadJsonFile turns its errors into
/// std::runtime_error naming the file.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

namespace surefoot::sim {

/// `text` as a JSON string literal, quotes included, control characters escaped.
std::string JsonString(const std::string& text);
/// `value` in the shortest text that reads back as the same double ("0.015", "1e-09"), or null
/// when it is not finite (so that a summary read back and merged gives the same figures).
std::string JsonNumber(double value);

/// `value` with `digits` significant digits ("1.015" for 1.0150000000000001 with 9), or null when
/// it is not finite: for files read by people as well (terrain.json).
std::string JsonNumber(double value, int digits);

/// Parses the JSON file at `path`. Throws std::runtime_error naming the path when it is missing,
/// unreadable or not valid JSON.
YAML::Node ReadJsonFile(const std::filesystem::path& path);

/// Writes `text` to `path` (truncating); throws std::runtime_error naming the path on failure.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace surefoot::sim
