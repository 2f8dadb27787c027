#pragma once
/// @file
/// The command-line arguments of surefoot-sim's commands (run, eval, vfa), read one at a time:
/// "--flag value" and "--flag=value" alike. Bad arguments throw UsageError (exit code 2) naming
/// the flag and the value.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario_runner.h"

namespace surefoot::sim {

class ArgReader {
 public:
  explicit ArgReader(const std::vector<std::string>& args) : args_(args) {}

  /// Moves to the next argument; false past the last.
  bool Next();
  /// The current argument, or its part before '=' for "--flag=value".
  const std::string& flag() const { return flag_; }
  /// The current argument as given.
  const std::string& arg() const { return args_[i_]; }
  /// Whether the current argument came as "--flag=value".
  bool has_inline_value() const { return inline_value_.has_value(); }
  /// The flag's value: what followed '=', or the next argument (consumed). Throws UsageError
  /// "FLAG needs a value" at the end of the arguments.
  std::string Value();

 private:
  const std::vector<std::string>& args_;
  std::size_t i_ = 0;
  bool started_ = false;
  std::string flag_;
  std::optional<std::string> inline_value_;
};

/// `text` as a finite number > 0; else UsageError "FLAG TEXT: not a positive number".
double ParsePositive(const std::string& flag, const std::string& text);
/// `text` as an unsigned 64-bit integer; else UsageError "FLAG TEXT: not a non-negative integer".
std::uint64_t ParseSeed(const std::string& flag, const std::string& text);

}  // namespace surefoot::sim
