#include "daemon/instance_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace surefoot::daemon {
namespace {

// The pid a lock object holds (0 if none can be read).
long HolderPid(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof(text) - 1, 0);
  if (n <= 0) return 0;
  return std::strtol(text, nullptr, 10);
}

}  // namespace

std::string InstanceLock::LockName(const std::string& what) { return "/surefoot-lock-" + what; }

InstanceLock::InstanceLock(const std::string& robot, const std::vector<std::string>& can_buses) {
  try {
    Take("robot-" + robot, "robot '" + robot + "'");
    for (const std::string& bus : can_buses) Take("can-" + bus, "CAN bus " + bus);
  } catch (...) {
    for (int fd : fds_) close(fd);
    throw;
  }
}

InstanceLock::~InstanceLock() {
  for (int fd : fds_) close(fd);  // drops the locks; the objects stay for the next daemon
}

void InstanceLock::Take(const std::string& what, const std::string& description) {
  const std::string name = LockName(what);
  const std::string path = "/dev/shm" + name;
  int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  bool writable = true;
  if (fd < 0 && errno == EACCES) {  // another user's object: a read-only fd can still lock
    fd = shm_open(name.c_str(), O_RDONLY | O_CLOEXEC, 0);
    writable = false;
  }
  if (fd < 0) {
    throw std::runtime_error("cannot take the lock of " + description + " (" + path +
                             "): shm_open failed: " + std::strerror(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const long pid = HolderPid(fd);
    close(fd);
    if (error == EWOULDBLOCK) {
      throw std::runtime_error(
          description + " is already controlled by surefootd" +
          (pid > 0 ? " pid " + std::to_string(pid) : std::string(" (pid unknown)")) +
          " (it holds " + path + "): one controller per robot; stop that one first");
    }
    throw std::runtime_error("cannot take the lock of " + description + " (" + path +
                             "): flock failed: " + std::strerror(error));
  }
  if (writable) {
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // The lock holds all the same; only the pid shown to a second daemon is missing.
    }
  }
  fds_.push_back(fd);
}

}  // namespace surefoot::daemon
