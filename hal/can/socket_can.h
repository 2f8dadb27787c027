#pragma once
/// @file
/// A raw SocketCAN socket per bus: RAII, non-blocking, batched I/O (sendmmsg/recvmmsg), error frames
/// parsed into flags. Opening throws (non-real-time); Send, Receive and WaitReadable are real-time:
/// they do not allocate, lock or throw, and report expected events (nothing to read, a full transmit
/// queue, a timeout) as an IoStatus.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "hal/can/can_frame.h"

namespace surefoot::hal::can {

/// Outcome of one real-time socket call.
enum class IoStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,  ///< nothing to read, or the transmit queue is full (EAGAIN, ENOBUFS)
  kTimeout,     ///< WaitReadable: nothing arrived in time
  kDown,        ///< the interface is down (ENETDOWN, ENXIO)
  kError,       ///< any other errno (see Result::error)
};
const char* ToString(IoStatus status) noexcept;

/// Bus events from error frames (linux/can/error.h classes), bitwise OR.
enum BusEvent : std::uint32_t {
  kBusEventNone = 0,
  kBusOff = 1u << 0,             ///< the controller went bus-off
  kErrorPassive = 1u << 1,       ///< controller rx/tx error-passive
  kErrorWarning = 1u << 2,       ///< controller rx/tx error counter at the warning level
  kOverflow = 1u << 3,           ///< controller rx/tx buffer overflow: frames were lost
  kTxTimeout = 1u << 4,          ///< transmission timed out
  kLostArbitration = 1u << 5,
  kProtocolViolation = 1u << 6,
  kTransceiverFault = 1u << 7,
  kNoAck = 1u << 8,              ///< nobody acknowledged a frame (motors unpowered, bus open)
  kBusErrorFrame = 1u << 9,      ///< bus error (may flood)
  kRestarted = 1u << 10,         ///< the controller restarted after bus-off
  kControllerProblem = 1u << 11, ///< any other controller problem
};
/// Events that leave the bus unusable or lose frames: bus-off, error-passive, overflow, tx timeout.
inline constexpr std::uint32_t kSeriousBusEvents = kBusOff | kErrorPassive | kOverflow | kTxTimeout;

/// Error frames seen by one Receive (or accumulated by the caller).
struct BusEvents {
  std::uint32_t flags = kBusEventNone;
  std::uint32_t error_frames = 0;
};

/// The BusEvent flags of one error frame: `can_id` with CAN_ERR_FLAG set, `data` its 8 data bytes.
std::uint32_t ParseErrorFrame(std::uint32_t can_id, const std::array<std::uint8_t, 8>& data) noexcept;

struct SocketOptions {
  int receive_buffer_bytes = 1 << 18;  ///< SO_RCVBUF request; 0 keeps the system default
  bool error_frames = true;            ///< subscribe to all error-frame classes (CAN_RAW_ERR_FILTER)
  /// CAN_RAW_LOOPBACK: other sockets on this host see the frames this one sends (what a vcan bus
  /// and any local monitor need). Frames are never echoed to this socket itself.
  bool loopback = true;
};

/// A bound raw CAN socket: an identity (non-copyable, non-movable; hold it by unique_ptr).
class CanSocket {
 public:
  static constexpr std::size_t kMaxBatch = 32;  ///< frames per sendmmsg/recvmmsg call

  /// Opens socket(PF_CAN, SOCK_RAW, CAN_RAW) on `interface`, makes it non-blocking, sets the options
  /// and binds it. Throws std::system_error (code = errno) naming the failed call, the interface and
  /// the errno text; std::invalid_argument for an empty name or one longer than 15 characters.
  explicit CanSocket(const std::string& interface, const SocketOptions& options = {});
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  struct Result {
    std::size_t count = 0;  ///< frames sent / stored
    IoStatus status = IoStatus::kOk;
    int error = 0;  ///< errno of the call that ended the transfer, 0 if none
  };

  /// Real-time. Sends `frames` in order, without waiting; stops at the first frame the kernel refuses
  /// (count says how many went out).
  Result Send(std::span<const CanFrame> frames) noexcept;
  /// Real-time. Stores the data frames already received, up to frames.size(), without waiting. Error
  /// frames are not stored: their flags are OR'd into `*events` and counted. kWouldBlock if nothing
  /// at all was read.
  Result Receive(std::span<CanFrame> frames, BusEvents* events) noexcept;
  /// Real-time. Waits until a frame can be read (kOk) or `timeout` passed (kTimeout).
  IoStatus WaitReadable(std::chrono::nanoseconds timeout) noexcept;

  int fd() const noexcept { return fd_; }
  const std::string& interface() const noexcept { return interface_; }

 private:
  struct Buffers;
  std::string interface_;
  int fd_ = -1;
  std::unique_ptr<Buffers> buffers_;  // allocated once here, so the per-cycle calls allocate nothing
};

}  // namespace surefoot::hal::can
