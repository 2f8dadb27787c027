#pragma once
// A test's own service-manager end of the notify protocol: an AF_UNIX datagram socket that
// NOTIFY_SOCKET points to while it exists.

#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace surefoot::daemon::testing {

class NotifySocket {
 public:
  NotifySocket() : path_("/tmp/surefoot-notify-" + std::to_string(getpid()) + ".sock") {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path_.c_str(), sizeof(address.sun_path) - 1);
    unlink(path_.c_str());
    ok_ = fd_ >= 0 &&
          bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  ~NotifySocket() {
    unsetenv("NOTIFY_SOCKET");
    close(fd_);
    unlink(path_.c_str());
  }

  bool ok() const { return ok_; }

  /// The next message, or nullopt after `timeout`.
  std::optional<std::string> Receive(std::chrono::milliseconds timeout) {
    pollfd entry{fd_, POLLIN, 0};
    if (poll(&entry, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
    if (n < 0) return std::nullopt;
    return std::string(buffer, static_cast<std::size_t>(n));
  }

  /// Every message that arrives within `duration`.
  std::vector<std::string> ReceiveFor(std::chrono::milliseconds duration) {
    std::vector<std::string> messages;
    const auto end = std::chrono::steady_clock::now() + duration;
    for (auto now = std::chrono::steady_clock::now(); now < end;
         now = std::chrono::steady_clock::now()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - now);
      if (auto message = Receive(left + std::chrono::milliseconds(1))) {
        messages.push_back(*message);
      }
    }
    return messages;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool ok_ = false;
};

inline int CountContaining(const std::vector<std::string>& messages, const std::string& text) {
  int count = 0;
  for (const auto& message : messages) count += message.find(text) != std::string::npos;
  return count;
}

}  // namespace surefoot::daemon::testing
