#pragma once
// Test set-up shared by the DDS tests: the project's loopback configuration, a robot name (DDS
// partition) of the test's own, and domains of their own configuration in one process.

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <string>

#include "idl/dds_entities.h"

namespace surefoot::dds::testing {

/// The project's loopback-only configuration file.
inline const std::string kLoopbackConfigUri =
    "file://" SUREFOOT_SOURCE_DIR "/config/dds/cyclonedds-loopback.xml";

// A bare `ctest` (without scripts/run-tests.sh) stays on loopback too: set before main, so
// before any participant, and inherited by the programs a test starts.
inline const bool kLoopbackConfigured = [] {
  setenv("CYCLONEDDS_URI", kLoopbackConfigUri.c_str(), 0);
  return true;
}();

/// A robot name no other test process uses: tests running in parallel stay apart.
inline std::string UniqueRobotName(const std::string& prefix) {
  static std::atomic<int> counter{0};
  return prefix + "-" + std::to_string(getpid()) + "-" + std::to_string(++counter);
}

/// The external domain every test domain joins (the default domain of surefootd/surefootctl).
inline constexpr int kExternalDomain = 0;

/// A domain of this process with `extra` configuration (XML fragments) on top of
/// CYCLONEDDS_URI, mapped onto kExternalDomain: participants in two such domains talk over
/// loopback UDP, as two processes would, instead of Cyclone's in-process short cut.
class LoopbackDomain {
 public:
  explicit LoopbackDomain(dds_domainid_t local_id, const std::string& extra = "")
      : domain_(local_id, std::string(std::getenv("CYCLONEDDS_URI")) +
                              ",<Domain Id=\"any\"><Discovery><ExternalDomainId>" +
                              std::to_string(kExternalDomain) +
                              "</ExternalDomainId></Discovery></Domain>" +
                              (extra.empty() ? "" : "," + extra)) {}
  dds_domainid_t id() const { return domain_.id(); }

 private:
  Domain domain_;
};

}  // namespace surefoot::dds::testing
