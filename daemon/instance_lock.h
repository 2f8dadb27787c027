#pragma once
/// @file
/// One controller per robot (library surefoot::daemon_shm): surefootd holds an exclusive lock
/// named after its robot, and one per CAN bus it drives, for as long as it runs. A second daemon
/// for the same robot (or the same buses) refuses to start with the first one's pid. The locks
/// are flock(2) locks on POSIX shared-memory objects (/dev/shm/surefoot-lock-NAME, holding the
/// holder's pid): the kernel drops them when the holder exits, however it exits, so a dead
/// daemon never blocks the next one.

#include <string>
#include <vector>

namespace surefoot::daemon {

/// An identity (non-copyable): the locks, held until destruction.
class InstanceLock {
 public:
  /// Takes the lock of robot `robot` and of each CAN interface in `can_buses` (none for --hal
  /// sim). Throws std::runtime_error naming the robot or bus, the lock and the pid of the daemon
  /// that holds it, or the reason it cannot be taken (e.g. another user's lock object).
  InstanceLock(const std::string& robot, const std::vector<std::string>& can_buses);
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;
  ~InstanceLock();

  /// The shared-memory name of the lock of `what` ("robot-aliengo", "can-vcan0").
  static std::string LockName(const std::string& what);

 private:
  void Take(const std::string& what, const std::string& description);
  std::vector<int> fds_;
};

}  // namespace surefoot::daemon
