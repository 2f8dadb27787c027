#pragma once
/// @file
/// One JSON object on one line, for surefootctl --json: a value built field by field. Numbers
/// that are not finite (NaN: not reported) are written as null, as JSON has no NaN.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace surefoot::client {

class JsonLine {
 public:
  JsonLine& Add(std::string_view key, std::string_view value) {
    Key(key);
    AppendString(value);
    return *this;
  }
  JsonLine& Add(std::string_view key, const char* value) { return Add(key, std::string_view(value)); }
  JsonLine& Add(std::string_view key, bool value) {
    Key(key);
    text_ += value ? "true" : "false";
    return *this;
  }
  JsonLine& Add(std::string_view key, double value) {
    Key(key);
    AppendNumber(value);
    return *this;
  }
  JsonLine& Add(std::string_view key, std::int64_t value) {
    Key(key);
    text_ += std::to_string(value);
    return *this;
  }
  JsonLine& Add(std::string_view key, std::uint64_t value) {
    Key(key);
    text_ += std::to_string(value);
    return *this;
  }
  JsonLine& Add(std::string_view key, int value) { return Add(key, std::int64_t{value}); }
  JsonLine& Add(std::string_view key, std::uint32_t value) { return Add(key, std::uint64_t{value}); }
  JsonLine& Add(std::string_view key, std::span<const double> values) {
    Key(key);
    text_ += '[';
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i > 0) text_ += ',';
      AppendNumber(values[i]);
    }
    text_ += ']';
    return *this;
  }
  /// A field whose value is already JSON (an object or an array).
  JsonLine& AddRaw(std::string_view key, std::string_view json) {
    Key(key);
    text_ += json;
    return *this;
  }

  /// The object, without a newline.
  std::string str() const { return text_ + "}"; }

  static std::string Number(double value) {
    JsonLine line;
    line.AppendNumber(value);
    return line.text_.substr(1);
  }

 private:
  void Key(std::string_view key) {
    if (text_.size() > 1) text_ += ',';
    AppendString(key);
    text_ += ':';
  }
  void AppendNumber(double value) {
    if (!std::isfinite(value)) {
      text_ += "null";
      return;
    }
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    text_.append(buffer, result.ptr);
  }
  void AppendString(std::string_view value) {
    text_ += '"';
    for (const char c : value) {
      switch (c) {
        case '"': text_ += "\\\""; break;
        case '\\': text_ += "\\\\"; break;
        case '\n': text_ += "\\n"; break;
        case '\t': text_ += "\\t"; break;
        case '\r': text_ += "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            static constexpr char kHex[] = "0123456789abcdef";
            text_ += "\\u00";
            text_ += kHex[(c >> 4) & 0xf];
            text_ += kHex[c & 0xf];
          } else {
            text_ += c;
          }
      }
    }
    text_ += '"';
  }

  std::string text_ = "{";
};

}  // namespace surefoot::client
