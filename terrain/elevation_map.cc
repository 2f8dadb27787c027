#include "terrain/elevation_map.h"

#include <algorithm>
#include <cstring>

namespace surefoot::terrain {

std::string_view ElevationMap::frame_name() const {
  return std::string_view(frame.data(), strnlen(frame.data(), frame.size()));
}

void ElevationMap::SetFrameName(std::string_view name) {
  const std::size_t n = std::min(name.size(), frame.size() - 1);
  std::copy_n(name.data(), n, frame.data());
  std::fill(frame.begin() + static_cast<std::ptrdiff_t>(n), frame.end(), '\0');
}

}  // namespace surefoot::terrain
