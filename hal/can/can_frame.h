#pragma once
/// @file
/// A classic CAN 2.0 data frame as the codecs see it: a plain value, independent of the socket layer
/// (which converts to and from linux `can_frame`).

#include <array>
#include <cstdint>

namespace surefoot::hal::can {

inline constexpr std::uint32_t kStandardIdMask = 0x7FF;       ///< 11-bit identifier
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;  ///< 29-bit identifier

/// One CAN frame: a value (copyable, 16 bytes). Bytes past `dlc` are zero on frames the codecs make
/// and are ignored on frames they parse.
struct CanFrame {
  std::uint32_t id = 0;  ///< 11-bit (or, with `extended`, 29-bit) identifier, no flag bits
  std::uint8_t dlc = 0;  ///< data length, 0..8
  bool extended = false; ///< 29-bit identifier (the motor protocol uses 11-bit ones only)
  bool remote = false;   ///< remote-transmission request (no data)
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

}  // namespace surefoot::hal::can
