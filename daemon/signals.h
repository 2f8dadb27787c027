#pragma once
/// @file
/// SIGTERM and SIGINT as events read from a signalfd: no signal handler, so no work is done in
/// one, and the daemon's main thread decides what a signal means.

#include <chrono>

namespace surefoot::daemon {

/// An identity (non-copyable). Construct it before any thread starts: it blocks SIGTERM and
/// SIGINT in the calling thread, and threads started later inherit the mask, so the signals
/// reach only the signalfd.
class TerminationSignals {
 public:
  /// Throws std::system_error if the mask or the signalfd cannot be set up.
  TerminationSignals();
  TerminationSignals(const TerminationSignals&) = delete;
  TerminationSignals& operator=(const TerminationSignals&) = delete;
  ~TerminationSignals();

  /// Waits up to `timeout` for SIGTERM or SIGINT. Returns the signal number, or 0 on timeout.
  int Wait(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
};

}  // namespace surefoot::daemon
