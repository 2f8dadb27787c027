// CanSocket over a real vcan0: open and bind, batched round trip between two sockets, the expected
// events as statuses, error frames from a peer parsed into flags.

#include "hal/can/socket_can.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>
#include <vector>

#include "tests/hal_can/vcan.h"

namespace surefoot::hal::can {
namespace {

constexpr const char* kBus = "vcan0";

// Receives until `want` data frames (want = 0: one error frame) arrived or a second passed.
std::vector<CanFrame> ReceiveFrames(CanSocket& s, std::size_t want, BusEvents* events) {
  std::vector<CanFrame> out;
  std::array<CanFrame, 64> buffer{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  const auto done = [&] { return want > 0 ? out.size() >= want : events->error_frames > 0; };
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    if (s.WaitReadable(std::chrono::milliseconds(50)) != IoStatus::kOk) continue;
    const auto got = s.Receive(buffer, events);
    out.insert(out.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(got.count));
  }
  return out;
}

TEST(CanSocketHil, OpensAndBindsVcan0) {
  SUREFOOT_NEED_VCAN(kBus);
  CanSocket s(kBus);
  EXPECT_GE(s.fd(), 0);
  EXPECT_EQ(s.interface(), kBus);
}

TEST(CanSocketHil, UnknownInterfaceNamesTheCallAndErrno) {
  SUREFOOT_NEED_VCAN(kBus);
  try {
    CanSocket s("nosuchcan9");
    FAIL() << "opened";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENODEV);
    EXPECT_STREQ(e.what(), "CAN bus 'nosuchcan9': ioctl(SIOCGIFINDEX) failed: No such device");
  }
}

TEST(CanSocketHil, BatchRoundTripKeepsContentAndOrder) {
  SUREFOOT_NEED_VCAN(kBus);
  CanSocket a(kBus), b(kBus);
  std::vector<CanFrame> sent;
  for (int i = 0; i < 100; ++i) {
    CanFrame f;
    f.extended = i % 7 == 0;
    f.id = f.extended ? 0x1ABCDE00u + static_cast<std::uint32_t>(i) : static_cast<std::uint32_t>(i * 19 % 0x7FF);
    f.dlc = static_cast<std::uint8_t>(i % 9);
    for (int k = 0; k < f.dlc; ++k) f.data[k] = static_cast<std::uint8_t>(i + 31 * k);
    sent.push_back(f);
  }
  const auto result = a.Send(sent);
  ASSERT_EQ(result.status, IoStatus::kOk) << ToString(result.status) << " errno " << result.error;
  ASSERT_EQ(result.count, sent.size());
  BusEvents events;
  const std::vector<CanFrame> got = ReceiveFrames(b, sent.size(), &events);
  EXPECT_EQ(got, sent);
  EXPECT_EQ(events.error_frames, 0u);
}

TEST(CanSocketHil, NothingToReadIsWouldBlock) {
  SUREFOOT_NEED_VCAN(kBus);
  CanSocket s(kBus);
  std::array<CanFrame, 4> buffer{};
  BusEvents events;
  const auto got = s.Receive(buffer, &events);
  EXPECT_EQ(got.status, IoStatus::kWouldBlock);
  EXPECT_EQ(got.count, 0u);
}

TEST(CanSocketHil, WaitReadableTimesOut) {
  SUREFOOT_NEED_VCAN(kBus);
  CanSocket s(kBus);
  EXPECT_EQ(s.WaitReadable(std::chrono::milliseconds(5)), IoStatus::kTimeout);
}

TEST(CanSocketHil, ErrorFrameFromAPeerIsParsedNotReturned) {
  SUREFOOT_NEED_VCAN(kBus);
  CanSocket receiver(kBus);
  // Raw, because CanFrame cannot carry CAN_ERR_FLAG.
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(kBus));
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  f.can_dlc = CAN_ERR_DLC;
  const ssize_t n = ::write(fd, &f, sizeof(f));
  const int error = errno;
  ::close(fd);
  if (n != static_cast<ssize_t>(sizeof(f))) {
    GTEST_SKIP() << "this kernel does not let a socket send an error frame on " << kBus << ": "
                 << std::strerror(error);
  }
  BusEvents events;
  const std::vector<CanFrame> got = ReceiveFrames(receiver, 0, &events);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(events.error_frames, 1u);
  EXPECT_EQ(events.flags, kBusOff);
}

}  // namespace
}  // namespace surefoot::hal::can
