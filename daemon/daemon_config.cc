#include "daemon/daemon_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "daemon/shm_state.h"

namespace surefoot::daemon {

void ValidateDaemonConfig(const DaemonConfig& config) {
  ValidateThreadConfig(config.rt, "daemon.rt");
  ValidateThreadConfig(config.mpc, "daemon.mpc");
  ValidateThreadConfig(config.supervisor, "daemon.supervisor");
  ValidateSafetyConfig(config.safety);
  if (!config.state_segment.empty()) ValidateShmName(config.state_segment);
  std::ostringstream message;
  if (!(config.supervisor_rate_hz > 0.0 && config.supervisor_rate_hz <= 1000.0)) {
    message << "daemon.supervisor_rate_hz = " << config.supervisor_rate_hz
            << " is out of range: (0, 1000] Hz";
  } else if (config.stack_prefault_bytes > kMaxStackPrefault) {
    message << "daemon.stack_prefault_bytes = " << config.stack_prefault_bytes
            << " is out of range: 0.." << kMaxStackPrefault;
  } else if (config.sit_down_duration <= std::chrono::nanoseconds::zero()) {
    message << "daemon.sit_down_duration = "
            << std::chrono::duration<double>(config.sit_down_duration).count()
            << " s is out of range: > 0 s";
  } else if (config.mpc_max_age <= std::chrono::nanoseconds::zero() ||
             config.mpc_max_age > std::chrono::seconds(2)) {
    message << "daemon.mpc_max_age = " << std::chrono::duration<double>(config.mpc_max_age).count()
            << " s is out of range: (0, 2] s";
  } else if (config.mpc_first_solution_timeout <= std::chrono::nanoseconds::zero() ||
             config.mpc_first_solution_timeout > std::chrono::seconds(10)) {
    message << "daemon.mpc_first_solution_timeout = "
            << std::chrono::duration<double>(config.mpc_first_solution_timeout).count()
            << " s is out of range: (0, 10] s";
  }
  if (!message.str().empty()) throw std::invalid_argument(message.str());
}

}  // namespace surefoot::daemon
