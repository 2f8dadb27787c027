#pragma once
// What the tests of a real surefootd process share: its command line (--hal sim on the flat
// scenario, no real-time privileges), waiting for a condition, and reading surefootctl's --json
// output.

#include <chrono>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace surefoot::testing {

inline bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The string or number value of "key" in a one-line JSON object ("" if absent).
inline std::string JsonField(const std::string& json, const std::string& key) {
  std::smatch match;
  if (std::regex_search(json, match, std::regex("\"" + key + "\":(\"([^\"]*)\"|[^,}]*)"))) {
    return match[2].matched ? match[2].str() : match[1].str();
  }
  return "";
}

/// Polls `done` every 20 ms until it holds (true) or `timeout` has passed (false).
template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// The command line of `surefootd` (the program's path) with the simulated robot on the flat
/// scenario, robot name (DDS partition) `robot`, state segment `segment`, and no real-time
/// priorities, CPU pinning or memory locking (test machines grant none).
inline std::vector<std::string> SurefootdSimArgs(const std::string& surefootd, const std::string& robot,
                                                 const std::string& segment) {
  return {surefootd,      "--hal",         "sim", "--scenario",    "config/scenarios/flat.yaml",
          "--robot",      robot,           "--state-segment",      segment,
          "--rt-priority", "0",            "--rt-cpu",             "-1",
          "--mpc-priority", "0",           "--mpc-cpu",            "-1",
          "--no-lock-memory"};
}

}  // namespace surefoot::testing
