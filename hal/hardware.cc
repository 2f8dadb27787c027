#include "hal/hardware.h"

namespace surefoot::hal {

std::string_view ToString(CycleStatus status) {
  switch (status) {
    case CycleStatus::kOk: return "ok";
    case CycleStatus::kDegraded: return "degraded";
    case CycleStatus::kError: return "error";
  }
  return "unknown";
}

std::string_view ToString(Lifecycle state) {
  switch (state) {
    case Lifecycle::kUnconfigured: return "unconfigured";
    case Lifecycle::kInactive: return "inactive";
    case Lifecycle::kActive: return "active";
  }
  return "unknown";
}

}  // namespace surefoot::hal
