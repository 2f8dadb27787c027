#include "hal/can/socket_can.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace surefoot::hal::can {

struct CanSocket::Buffers {
  std::array<can_frame, kMaxBatch> frames{};
  std::array<iovec, kMaxBatch> iov{};
  std::array<mmsghdr, kMaxBatch> headers{};
};

namespace {

[[noreturn]] void ThrowErrno(int error, const std::string& interface, const char* call) {
  throw std::system_error(error, std::generic_category(),
                          "CAN bus '" + interface + "': " + call + " failed");
}

IoStatus StatusOfErrno(int error) {
  switch (error) {
    case EAGAIN:
    case ENOBUFS: return IoStatus::kWouldBlock;
    case ENETDOWN:
    case ENXIO:
    case ENODEV: return IoStatus::kDown;
    default: return IoStatus::kError;
  }
}

void ToLinux(const CanFrame& in, can_frame* out) {
  std::memset(out, 0, sizeof(*out));
  out->can_id = in.extended ? ((in.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (in.id & CAN_SFF_MASK);
  if (in.remote) out->can_id |= CAN_RTR_FLAG;
  out->can_dlc = std::min<std::uint8_t>(in.dlc, CAN_MAX_DLEN);
  std::memcpy(out->data, in.data.data(), CAN_MAX_DLEN);
}

void FromLinux(const can_frame& in, CanFrame* out) {
  out->extended = (in.can_id & CAN_EFF_FLAG) != 0;
  out->remote = (in.can_id & CAN_RTR_FLAG) != 0;
  out->id = in.can_id & (out->extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out->dlc = std::min<std::uint8_t>(in.can_dlc, CAN_MAX_DLEN);
  std::memcpy(out->data.data(), in.data, CAN_MAX_DLEN);
}

}  // namespace

const char* ToString(IoStatus status) noexcept {
  switch (status) {
    case IoStatus::kOk: return "ok";
    case IoStatus::kWouldBlock: return "would block";
    case IoStatus::kTimeout: return "timeout";
    case IoStatus::kDown: return "interface down";
    case IoStatus::kError: return "error";
  }
  return "unknown";
}

std::uint32_t ParseErrorFrame(std::uint32_t can_id, const std::array<std::uint8_t, 8>& data) noexcept {
  const std::uint32_t cls = can_id & CAN_ERR_MASK;
  std::uint32_t flags = kBusEventNone;
  if (cls & CAN_ERR_TX_TIMEOUT) flags |= kTxTimeout;
  if (cls & CAN_ERR_LOSTARB) flags |= kLostArbitration;
  if (cls & CAN_ERR_CRTL) {
    const std::uint8_t crtl = data[1];
    if (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) flags |= kErrorPassive;
    if (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) flags |= kErrorWarning;
    if (crtl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) flags |= kOverflow;
    if (crtl == CAN_ERR_CRTL_UNSPEC) flags |= kControllerProblem;  // CRTL_ACTIVE alone is a recovery
  }
  if (cls & CAN_ERR_PROT) flags |= kProtocolViolation;
  if (cls & CAN_ERR_TRX) flags |= kTransceiverFault;
  if (cls & CAN_ERR_ACK) flags |= kNoAck;
  if (cls & CAN_ERR_BUSOFF) flags |= kBusOff;
  if (cls & CAN_ERR_BUSERROR) flags |= kBusErrorFrame;
  if (cls & CAN_ERR_RESTARTED) flags |= kRestarted;
  return flags;
}

CanSocket::CanSocket(const std::string& interface, const SocketOptions& options)
    : interface_(interface), buffers_(std::make_unique<Buffers>()) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw std::invalid_argument("CAN bus interface name '" + interface + "' has " +
                                std::to_string(interface.size()) +
                                " characters; allowed: 1.." + std::to_string(IFNAMSIZ - 1));
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) ThrowErrno(errno, interface_, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  try {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, interface.c_str(), interface.size() + 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) ThrowErrno(errno, interface_, "ioctl(SIOCGIFINDEX)");
    const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
      ThrowErrno(errno, interface_, "setsockopt(CAN_RAW_ERR_FILTER)");
    }
    const int loopback = options.loopback ? 1 : 0;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof(loopback)) < 0) {
      ThrowErrno(errno, interface_, "setsockopt(CAN_RAW_LOOPBACK)");
    }
    if (options.receive_buffer_bytes > 0 &&
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
                     sizeof(options.receive_buffer_bytes)) < 0) {
      ThrowErrno(errno, interface_, "setsockopt(SO_RCVBUF)");
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
      ThrowErrno(errno, interface_, "bind");
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
  Buffers& b = *buffers_;
  for (std::size_t i = 0; i < kMaxBatch; ++i) {
    b.iov[i].iov_base = &b.frames[i];
    b.iov[i].iov_len = sizeof(can_frame);
    b.headers[i].msg_hdr.msg_iov = &b.iov[i];
    b.headers[i].msg_hdr.msg_iovlen = 1;
  }
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) ::close(fd_);
}

CanSocket::Result CanSocket::Send(std::span<const CanFrame> frames) noexcept {
  Result result;
  Buffers& b = *buffers_;
  while (result.count < frames.size()) {
    const std::size_t n = std::min(kMaxBatch, frames.size() - result.count);
    for (std::size_t i = 0; i < n; ++i) ToLinux(frames[result.count + i], &b.frames[i]);
    const int sent = ::sendmmsg(fd_, b.headers.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (sent < 0) {
      if (errno == EINTR) continue;
      result.error = errno;
      result.status = StatusOfErrno(errno);
      return result;
    }
    // The kernel may take part of a batch: the next call says why it stopped.
    result.count += static_cast<std::size_t>(sent);
  }
  return result;
}

CanSocket::Result CanSocket::Receive(std::span<CanFrame> frames, BusEvents* events) noexcept {
  Result result;
  Buffers& b = *buffers_;
  bool read_any = false;
  while (result.count < frames.size()) {
    const std::size_t n = std::min(kMaxBatch, frames.size() - result.count);
    const int got = ::recvmmsg(fd_, b.headers.data(), static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
    if (got < 0) {
      if (errno == EINTR) continue;
      result.error = errno;
      result.status = StatusOfErrno(errno);
      if (result.status == IoStatus::kWouldBlock && read_any) result.status = IoStatus::kOk;
      return result;
    }
    if (got == 0) break;
    read_any = true;
    for (int i = 0; i < got; ++i) {
      const can_frame& f = b.frames[static_cast<std::size_t>(i)];
      if (b.headers[static_cast<std::size_t>(i)].msg_len != sizeof(can_frame)) continue;  // not classic CAN
      if (f.can_id & CAN_ERR_FLAG) {
        std::array<std::uint8_t, 8> data{};
        std::memcpy(data.data(), f.data, data.size());
        events->flags |= ParseErrorFrame(f.can_id, data);
        ++events->error_frames;
        continue;
      }
      FromLinux(f, &frames[result.count++]);
    }
    if (static_cast<std::size_t>(got) < n) break;  // the queue is empty
  }
  return result;
}

IoStatus CanSocket::WaitReadable(std::chrono::nanoseconds timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const timespec ts{static_cast<time_t>(timeout.count() / 1'000'000'000),
                    static_cast<long>(timeout.count() % 1'000'000'000)};
  for (;;) {
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return IoStatus::kOk;
    if (r == 0) return IoStatus::kTimeout;
    if (errno != EINTR) return StatusOfErrno(errno);
  }
}

}  // namespace surefoot::hal::can
