#pragma once
// What the tests of `surefoot-sim eval` and `surefoot-sim plot` share: running the real program
// (tests/testing/child_process.h), reading and writing files, checking PNG files, and whether
// matplotlib is there (skip with the reason where it is not, fail instead where
// SUREFOOT_REQUIRE_MATPLOTLIB=1).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/testing/child_process.h"

namespace surefoot::testing {

namespace fs = std::filesystem;

inline const fs::path kSource = SUREFOOT_SOURCE_DIR;

inline fs::path EvalTempDir(const std::string& name) {
  const fs::path dir = fs::path(SUREFOOT_BINARY_DIR) / "tests_output" / "eval" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `surefoot-sim ARGS...` to its end (from the test's working directory, the source root) and
// returns its exit code and output (tests/testing/child_process.h); `env` is set on top of this
// process's environment.
inline ChildResult RunSim(const std::vector<std::string>& args,
                          const std::map<std::string, std::string>& env = {},
                          std::chrono::seconds timeout = std::chrono::seconds(800)) {
  std::vector<std::string> argv{SUREFOOT_SIM};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProgram(argv, timeout, env);
}

inline void WriteExecutable(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

// Width and height of a PNG file; {0, 0} if it is not one.
inline std::pair<std::uint32_t, std::uint32_t> PngSize(const fs::path& path) {
  const std::string bytes = ReadText(path);
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

inline bool RequireMatplotlib() {
  const char* value = std::getenv("SUREFOOT_REQUIRE_MATPLOTLIB");
  return value != nullptr && std::string(value) == "1";
}

// Empty if /usr/bin/python3 imports matplotlib, else why not.
inline std::string WhyNoMatplotlib() {
  if (::access("/usr/bin/python3", X_OK) != 0) return "/usr/bin/python3 is missing";
  const int status =
      std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "python3-matplotlib is missing for /usr/bin/python3";
  }
  return "";
}

}  // namespace surefoot::testing

// Skips (or, with SUREFOOT_REQUIRE_MATPLOTLIB=1, fails) the current test without matplotlib.
#define SUREFOOT_NEED_MATPLOTLIB()                                                               \
  do {                                                                                           \
    const std::string surefoot_why = ::surefoot::testing::WhyNoMatplotlib();                     \
    if (!surefoot_why.empty()) {                                                                 \
      if (::surefoot::testing::RequireMatplotlib()) {                                            \
        FAIL() << surefoot_why << " (SUREFOOT_REQUIRE_MATPLOTLIB=1: plots are required)";        \
      }                                                                                          \
      GTEST_SKIP() << surefoot_why << " (apt-get install python3-matplotlib)";                   \
    }                                                                                            \
  } while (false)
