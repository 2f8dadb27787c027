#include "daemon/notify.h"

#include <systemd/sd-daemon.h>

#include <string>

namespace surefoot::daemon {
namespace {

void Send(std::string_view head, std::string_view status) {
  std::string message(head);
  if (!status.empty()) {
    if (!message.empty()) message += '\n';
    message += "STATUS=";
    message += status;
  }
  sd_notify(0, message.c_str());
}

}  // namespace

void NotifyReady(std::string_view status) { Send("READY=1", status); }
void NotifyStatus(std::string_view status) { Send("", status); }
void NotifyStopping(std::string_view status) { Send("STOPPING=1", status); }

std::optional<std::chrono::microseconds> WatchdogInterval() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return std::nullopt;
  return std::chrono::microseconds(usec);
}

WatchdogPinger::WatchdogPinger(std::chrono::microseconds interval,
                               std::function<std::uint64_t()> progress)
    : thread_([this, interval, progress = std::move(progress)] { Run(interval, progress); }) {}

WatchdogPinger::~WatchdogPinger() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void WatchdogPinger::Run(std::chrono::microseconds interval,
                         std::function<std::uint64_t()> progress) {
  std::uint64_t last = progress();
  bool stalled = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, interval / 2, [this] { return stop_; })) {
    const std::uint64_t now = progress();
    if (now != last) {
      sd_notify(0, "WATCHDOG=1");
      stalled = false;
    } else if (!stalled) {
      stalled = true;
      NotifyStatus("rt loop stalled at cycle " + std::to_string(now) +
                   ": watchdog pings withheld");
    }
    last = now;
  }
}

}  // namespace surefoot::daemon
