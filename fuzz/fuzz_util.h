#pragma once
// What the fuzz targets share: turning bytes into a file a loader reads, and the rule that a
// refusal is an exception with a message (an empty message is a bug too).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace surefoot::fuzz {

/// A file of this process that each input overwrites (in $TMPDIR or /tmp), for loaders that read
/// files. `name` keeps the suffix a loader may look at.
inline const std::string& ScratchFile(const char* name) {
  static const std::string path = [name] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp != nullptr ? tmp : "/tmp") + "/surefoot-fuzz-" +
           std::to_string(getpid()) + "-" + name;
  }();
  return path;
}

inline void WriteFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);
}

/// A refusal must say why.
inline void CheckRefusal(const std::exception& error) {
  if (error.what() == nullptr || error.what()[0] == '\0') std::abort();
}

}  // namespace surefoot::fuzz
