// Error frames (linux/can/error.h) into BusEvent flags, and the socket's argument checks that need
// no CAN in the kernel.

#include <linux/can.h>
#include <linux/can/error.h>

#include <gtest/gtest.h>

#include <stdexcept>

#include "hal/can/socket_can.h"

namespace surefoot::hal::can {
namespace {

TEST(ParseErrorFrame, BusOff) {
  EXPECT_EQ(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {}), kBusOff);
}

TEST(ParseErrorFrame, ControllerDetailsFromByteOne) {
  std::array<std::uint8_t, 8> data{};
  data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_RX_OVERFLOW;
  EXPECT_EQ(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_CRTL, data), kErrorPassive | kErrorWarning | kOverflow);
}

TEST(ParseErrorFrame, BackToErrorActiveIsNoProblem) {
  std::array<std::uint8_t, 8> data{};
  data[1] = CAN_ERR_CRTL_ACTIVE;
  EXPECT_EQ(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_CRTL, data), kBusEventNone);
}

TEST(ParseErrorFrame, SeveralClassesAtOnce) {
  EXPECT_EQ(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_ACK | CAN_ERR_PROT | CAN_ERR_RESTARTED, {}),
            kNoAck | kProtocolViolation | kRestarted);
}

TEST(ParseErrorFrame, BusOffIsSerious) {
  EXPECT_NE(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {}) & kSeriousBusEvents, 0u);
  EXPECT_EQ(ParseErrorFrame(CAN_ERR_FLAG | CAN_ERR_ACK, {}) & kSeriousBusEvents, 0u);
}

TEST(CanSocket, RefusesAnOverlongInterfaceName) {
  try {
    CanSocket socket("can_interface_0123");
    FAIL() << "opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CAN bus interface name 'can_interface_0123' has 18 characters; allowed: 1..15");
  }
}

}  // namespace
}  // namespace surefoot::hal::can
