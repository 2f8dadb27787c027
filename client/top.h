#pragma once
/// @file
/// surefootctl top: the rt loop's full state, read from surefootd's shared-memory state segment
/// (daemon/shm_state.h) on the same machine, without DDS.

#include <atomic>
#include <ostream>

#include "client/surefootctl.h"

namespace surefoot::client {

/// Prints options.count frames (0: until `interrupted`) at options.rate_hz from the segment
/// options.segment. Returns kExitOk, kExitUsage for a bad segment name, or kExitTimeout when
/// there is no (usable) segment: surefootd is not running here.
int RunTop(const Options& options, std::ostream& out, std::ostream& err,
           const std::atomic<bool>& interrupted);

}  // namespace surefoot::client
