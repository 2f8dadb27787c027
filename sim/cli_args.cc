#include "sim/cli_args.h"

#include <charconv>
#include <cmath>

namespace surefoot::sim {

bool ArgReader::Next() {
  if (started_) ++i_;
  started_ = true;
  if (i_ >= args_.size()) return false;
  flag_ = args_[i_];
  inline_value_.reset();
  if (flag_.rfind("--", 0) == 0) {
    const std::size_t equals = flag_.find('=');
    if (equals != std::string::npos) {
      inline_value_ = flag_.substr(equals + 1);
      flag_ = flag_.substr(0, equals);
    }
  }
  return true;
}

std::string ArgReader::Value() {
  if (inline_value_) return *inline_value_;
  if (i_ + 1 >= args_.size()) throw UsageError(flag_ + " needs a value");
  return args_[++i_];
}

double ParsePositive(const std::string& flag, const std::string& text) {
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() ||
      !std::isfinite(value) || value <= 0.0) {
    throw UsageError(flag + " " + text + ": not a positive number");
  }
  return value;
}

std::uint64_t ParseSeed(const std::string& flag, const std::string& text) {
  std::uint64_t seed = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || text.empty()) {
    throw UsageError(flag + " " + text + ": not a non-negative integer");
  }
  return seed;
}

}  // namespace surefoot::sim
