#pragma once
/// @file
/// The service manager's notify protocol (libsystemd's sd_notify) for surefootd under systemd
/// (Type=notify, WatchdogSec): READY=1, STATUS= lines, STOPPING=1, and WATCHDOG=1 from a thread
/// that pings only while the rt loop's cycle counter advances. Without NOTIFY_SOCKET in the
/// environment every message is dropped silently.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

namespace surefoot::daemon {

void NotifyReady(std::string_view status);
void NotifyStatus(std::string_view status);
void NotifyStopping(std::string_view status);

/// The watchdog interval the service manager asks for (WATCHDOG_USEC, for this process), or
/// nullopt when there is none.
std::optional<std::chrono::microseconds> WatchdogInterval();

/// Sends WATCHDOG=1 every half `interval` while `progress()` (the rt loop's cycle count) has
/// advanced since the previous check; while it stalls it sends none, and one STATUS= line says
/// so. An identity (non-copyable); the destructor stops the thread.
class WatchdogPinger {
 public:
  WatchdogPinger(std::chrono::microseconds interval, std::function<std::uint64_t()> progress);
  WatchdogPinger(const WatchdogPinger&) = delete;
  WatchdogPinger& operator=(const WatchdogPinger&) = delete;
  ~WatchdogPinger();

 private:
  void Run(std::chrono::microseconds interval, std::function<std::uint64_t()> progress);

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace surefoot::daemon
