#include "tests/hal_can/vcan.h"

#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace surefoot::hal::can::testing {

std::string VcanUnavailableReason(const std::string& interface) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    const int error = errno;
    return std::string("this kernel has no SocketCAN: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: ") +
           std::strerror(error) + (error == EAFNOSUPPORT ? " (EAFNOSUPPORT)" : "") +
           "; scripts/run-hil-tests.sh runs these tests in a VM";
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  std::string reason;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
    reason = "no interface '" + interface + "' (" + std::strerror(errno) +
             "); create it with: ip link add dev " + interface + " type vcan && ip link set " +
             interface + " up";
  } else if ((ifr.ifr_flags & IFF_UP) == 0) {
    reason = "interface '" + interface + "' is down; ip link set " + interface + " up";
  }
  ::close(fd);
  return reason;
}

bool VcanRequired() {
  const char* value = std::getenv("SUREFOOT_REQUIRE_VCAN");
  return value != nullptr && std::string(value) == "1";
}

}  // namespace surefoot::hal::can::testing
