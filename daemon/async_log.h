#pragma once
/// @file
/// surefootd's log (library surefoot::daemon_log): lines go into a bounded queue and a thread of
/// their own, `log`, writes them to stderr. A producer never waits for stderr: a slow reader of
/// the daemon's output (journald under load, a full pipe) costs dropped lines, counted and
/// reported once the writer catches up, never a stalled command path. Not for the real-time
/// threads (formatting allocates); any other thread may log.

#include <cstdarg>
#include <cstdint>
#include <string_view>

namespace surefoot::daemon {

/// The process's log: an identity (one per process, never destroyed, so that a writer still
/// blocked in write(2) at exit does not hold up the exit).
class AsyncLog {
 public:
  static constexpr std::size_t kMaxLines = 512;       ///< queued lines before drops
  static constexpr std::size_t kMaxLineLength = 480;  ///< longer lines are cut (with "...")

  /// The process's log; its thread starts on the first call.
  static AsyncLog& Instance();

  /// Queues `line` (a newline is added); false if the queue was full and the line dropped.
  bool Write(std::string_view line) noexcept;
  /// printf-style Write.
  bool Printf(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));

  /// Waits up to `timeout_ms` for the queue to empty; returns whether it did.
  bool Flush(int timeout_ms) noexcept;

  /// Lines written to stderr, and lines dropped because the queue was full, so far.
  std::uint64_t written() const noexcept;
  std::uint64_t dropped() const noexcept;

 private:
  AsyncLog();
  struct State;
  State* state_;
};

}  // namespace surefoot::daemon
