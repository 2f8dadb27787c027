#pragma once
// Whether a vcan interface can carry the SocketCAN tests here. Tests skip with the reason where it
// cannot, and fail instead where SUREFOOT_REQUIRE_VCAN=1 (CI, the VM runner).

#include <gtest/gtest.h>

#include <string>

namespace surefoot::hal::can::testing {

/// "" if `interface` exists, is up, and a CAN_RAW socket can be opened; otherwise why not.
std::string VcanUnavailableReason(const std::string& interface);
/// True if SUREFOOT_REQUIRE_VCAN=1.
bool VcanRequired();

}  // namespace surefoot::hal::can::testing

// Skips (or, with SUREFOOT_REQUIRE_VCAN=1, fails) the current test when `interface` is unusable.
#define SUREFOOT_NEED_VCAN(interface)                                                          \
  do {                                                                                         \
    const std::string surefoot_why = ::surefoot::hal::can::testing::VcanUnavailableReason(interface); \
    if (!surefoot_why.empty()) {                                                               \
      if (::surefoot::hal::can::testing::VcanRequired()) {                                     \
        FAIL() << surefoot_why << " (SUREFOOT_REQUIRE_VCAN=1: vcan is required)";              \
      }                                                                                        \
      GTEST_SKIP() << surefoot_why;                                                            \
    }                                                                                          \
  } while (0)
